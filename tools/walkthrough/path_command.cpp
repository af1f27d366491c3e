#include "tools/walkthrough/path_command.hpp"

#include "engine/scene/scene_light.hpp"
#include "io/path_writer.hpp"
#include "io/scene_source.hpp"
#include "tools/walkthrough/scene_file_options.hpp"

#include <cstdio>
#include <memory>

namespace wt {

namespace {

struct PathSettings {
  std::string scene = "atrium", out;
  SceneFileArgs file;
};

int run_path(const PathSettings& s) {
  const SceneSource src = load_scene(s.scene, obj_options(s.file), "");
  write_path(s.out, src.path);
  const char* what = src.path_kind == "orbit"
                         ? "an orbit from outside (the scene is open above, or no walk "
                           "inside it stays clear of its triangles)"
                     : src.path_kind == "free walk"
                         ? "the longest straight walk through free space at eye height"
                     : src.path_kind == "walk"
                         ? "a walk at eye height down the scene's -z (clear of its "
                           "triangles)"
                         : "the scene's own path";
  std::fprintf(stderr, "walkthrough: path of '%s': %s, %d frames at %.3g fps, in '%s'\n",
               src.scene.name.c_str(), what, src.path.frame_count(), src.path.fps(),
               s.out.c_str());
  return 0;
}

}  // namespace

void add_path_command(CLI::App& app, int* status) {
  auto settings = std::make_shared<PathSettings>();
  PathSettings& s = *settings;
  CLI::App* cmd = app.add_subcommand(
      "path",
      "Write the camera path a render would use (the default one of a scene "
      "without a path: in free space) as a path file to edit");
  cmd->add_option("--scene", s.scene, "atrium, cornell, or an OBJ file")
      ->capture_default_str();
  add_scene_file_options(cmd, s.file);  // the default lights are geometry the path avoids
  cmd->add_option("-o,--out", s.out, "the path file (.json)")->required();
  cmd->callback([settings, status] { *status = run_path(*settings); });
}

}  // namespace wt
