#pragma once
// Resolves --scene: a built-in name (atrium, cornell) or an OBJ file, and the path that
// goes with it (--path, else the built-in scene's own, else a default inside the bounds).
#include "engine/scene/camera_path.hpp"
#include "engine/scene/scene.hpp"
#include "io/obj_reader.hpp"

#include <string>

namespace wt {

struct SceneSource {
  Scene scene;
  CameraPath path;
  LightChoice light;  // what --light did (scenes from files; built-ins on request)
  // The path's origin: "file", "built-in", or the default path's kind ("walk", "orbit").
  std::string path_kind = "file";
};

SceneSource load_scene(const std::string& scene_name, const ObjOptions& obj,
                       const std::string& path_file);

}  // namespace wt
