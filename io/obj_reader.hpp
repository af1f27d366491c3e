#pragma once
// Wavefront OBJ/MTL (tinyobjloader) into a wt::Scene.
#include "engine/scene/scene.hpp"
#include "engine/scene/scene_light.hpp"

#include <string>

namespace wt {

enum class UpAxis { Y, Z };

struct ObjOptions {
  double scale = 1.0;     // --scale: the conference room needs 0.003 to be in metres
  UpAxis up = UpAxis::Y;  // --up z rotates a z-up file into the engine's y-up world
  SceneLight light = SceneLight::Auto;  // --light (engine/scene/scene_light.hpp)
};

// Every OBJ group or shape becomes one object (split further by material), ids in file
// order. MTL to material class:
//   Ke > 0                         -> Emissive
//   illum 4/6/7, or d < 1, or Tf < 1 with Ni > 1   -> Glass
//   illum 3/5                      -> Mirror
//   max(Ks) >= 0.3 and Ns >= 10    -> Glossy (weaker lobes are folded into the diffuse)
//   otherwise                      -> Diffuse
// Throws wt::Error naming the file (and line where known) on a missing or malformed
// file, a NaN/Inf vertex, an index out of range, or a scene with no triangles.
Scene read_obj(const std::string& path, const ObjOptions& options);

}  // namespace wt
