#include "tools/walkthrough/scene_file_options.hpp"

#include "engine/scene/scene_light.hpp"
#include "tools/cli/option_values.hpp"

namespace wt {

void add_scene_file_options(CLI::App* cmd, SceneFileArgs& args) {
  cmd->add_option("--scale", args.scale,
                  "OBJ: scale to metres (the conference room needs 0.003)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  cmd->add_option("--up", args.up, "OBJ: up axis")
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "z"}));
  cmd->add_option(
         "--light", args.light,
         "auto (a scene from a file gets the default ceiling lights too when its "
         "own are dim or missing), scene (its own only), default (the default "
         "lights only), both")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "scene", "default", "both"}));
}

ObjOptions obj_options(const SceneFileArgs& args) {
  ObjOptions o;
  o.scale = args.scale;
  o.up = args.up == "z" ? UpAxis::Z : UpAxis::Y;
  o.light = parse_scene_light(args.light);
  return o;
}

}  // namespace wt
