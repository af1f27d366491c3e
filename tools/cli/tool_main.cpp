#include "tools/cli/tool_main.hpp"

#include "budgets/allocator_policy.hpp"
#include "engine/util/error.hpp"

#include <cstdio>
#include <string>

namespace wt {

int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  configure_allocator();  // before the commands start any thread
  const std::string name =
      app.get_name().empty() ? std::string("walkthrough") : app.get_name();
  const auto usage = [&](const char* what) {
    std::fprintf(stderr, "%s: error: %s\nRun with --help for more information.\n",
                 name.c_str(), what);
    return 2;
  };
  try {
    app.parse(argc, argv);
    return body ? body() : 0;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return usage(e.what());  // the parser's refusals read like the program's own
  } catch (const UsageError& e) {
    return usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
    return 1;
  }
}

}  // namespace wt
