// walkthrough: renders camera walkthroughs with ray-traced keyframes and image-based
// in-betweens (see README.md).
#include "engine/run/run_fingerprint.hpp"
#include "engine/util/error.hpp"
#include "tools/walkthrough/aqm_command.hpp"
#include "tools/walkthrough/bench_command.hpp"
#include "tools/walkthrough/info_command.hpp"
#include "tools/walkthrough/render_command.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  CLI::App app{"walkthrough: perception-guided hybrid rendering of camera walkthroughs"};
  app.set_version_flag("--version", std::string("walkthrough ") + wt::program_version());
  app.require_subcommand(1);
  int status = 0;
  wt::add_render_command(app, &status);
  wt::add_aqm_command(app, &status);
  wt::add_info_command(app, &status);
  wt::add_bench_command(app, &status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // The parser's own refusals read like the program's: one prefix, exit status 2.
    std::fprintf(stderr,
                 "walkthrough: error: %s\nRun with --help for more information.\n",
                 e.what());
    return 2;
  } catch (const wt::UsageError& e) {
    std::fprintf(stderr,
                 "walkthrough: error: %s\nRun with --help for more information.\n",
                 e.what());
    return 2;
  } catch (const wt::Error& e) {
    std::fprintf(stderr, "walkthrough: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walkthrough: error: %s\n", e.what());
    return 1;
  }
  return status;
}
