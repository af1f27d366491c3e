// walkthrough: renders camera walkthroughs with ray-traced keyframes and image-based
// in-betweens (see README.md).
#include "engine/run/run_fingerprint.hpp"
#include "tools/cli/tool_main.hpp"
#include "tools/walkthrough/aqm_command.hpp"
#include "tools/walkthrough/bench_command.hpp"
#include "tools/walkthrough/info_command.hpp"
#include "tools/walkthrough/path_command.hpp"
#include "tools/walkthrough/render_command.hpp"
#include "tools/walkthrough/sheet_command.hpp"

#include <string>

int main(int argc, char** argv) {
  CLI::App app{"walkthrough: perception-guided hybrid rendering of camera walkthroughs",
               "walkthrough"};
  app.set_version_flag("-V,--version",
                       std::string("walkthrough ") + wt::program_version());
  app.require_subcommand(1);
  int status = 0;
  wt::add_render_command(app, &status);
  wt::add_aqm_command(app, &status);
  wt::add_info_command(app, &status);
  wt::add_bench_command(app, &status);
  wt::add_sheet_command(app, &status);
  wt::add_path_command(app, &status);
  // The commands run in their callbacks, inside the parse.
  return wt::run_tool(app, argc, argv, [&] { return status; });
}
