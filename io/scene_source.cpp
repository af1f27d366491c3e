#include "io/scene_source.hpp"

#include "engine/scene/builtin_scenes.hpp"
#include "engine/scene/free_space.hpp"
#include "io/path_reader.hpp"

namespace wt {

SceneSource load_scene(const std::string& name, const ObjOptions& obj,
                       const std::string& path_file) {
  SceneSource s;
  bool has_path = false;
  if (name == "atrium") {
    s.scene = make_atrium();
    s.path = atrium_path();
    s.path_kind = "built-in";
    has_path = true;
  } else if (name == "cornell") {
    s.scene = make_cornell_box();
    s.path = cornell_path();
    s.path_kind = "built-in";
    has_path = true;
  } else {
    s.scene = read_obj(name, obj);
  }
  // A scene from a file gets light that shows it; a built-in one is lit as designed
  // unless --light asks otherwise.
  s.light = apply_scene_light(
      s.scene, has_path && obj.light == SceneLight::Auto ? SceneLight::Scene : obj.light);
  if (!path_file.empty())
    s.path = read_path(path_file);
  else if (!has_path) {
    // After the light: the default panels are geometry the camera must keep clear of.
    DefaultPath d = free_space_path(s.scene);
    s.path = std::move(d.path);
    s.path_kind = d.kind;
  }
  return s;
}

}  // namespace wt
