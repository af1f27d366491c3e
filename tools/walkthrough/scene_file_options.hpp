#pragma once
// How `render`, `info` and `path` read a scene from a file: --scale, --up and --light,
// declared and turned into ObjOptions in one place.
#include "io/obj_reader.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace wt {

struct SceneFileArgs {
  double scale = 1.0;
  std::string up = "y";
  std::string light = "auto";
};

void add_scene_file_options(CLI::App* cmd, SceneFileArgs& args);
ObjOptions obj_options(const SceneFileArgs& args);

}  // namespace wt
