#include "tools/walkthrough/path_command.hpp"

#include "engine/scene/scene_light.hpp"
#include "io/path_writer.hpp"
#include "io/scene_source.hpp"
#include "tools/cli/option_values.hpp"

#include <cstdio>
#include <memory>

namespace wt {

namespace {

struct PathSettings {
  std::string scene = "atrium", up = "y", light = "auto", out;
  double scale = 1;
};

int run_path(const PathSettings& s) {
  ObjOptions obj;
  obj.scale = s.scale;
  obj.up = s.up == "z" ? UpAxis::Z : UpAxis::Y;
  obj.light = parse_scene_light(s.light);
  const SceneSource src = load_scene(s.scene, obj, "");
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
      "path", "Write the camera path a render would use (the default one of a scene "
              "without a path: in free space) as a path file to edit");
  cmd->add_option("--scene", s.scene, "atrium, cornell, or an OBJ file")
      ->capture_default_str();
  cmd->add_option("--scale", s.scale, "OBJ: scale to metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  cmd->add_option("--up", s.up, "OBJ: up axis")
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "z"}));
  cmd->add_option("--light", s.light, "as render (the default lights are geometry too)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "scene", "default", "both"}));
  cmd->add_option("-o,--out", s.out, "the path file (.json)")->required();
  cmd->callback([settings, status] { *status = run_path(*settings); });
}

}  // namespace wt
