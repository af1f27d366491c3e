#pragma once
// Which light a scene from a file is rendered with. Scenes people download often light
// little or nothing of themselves (lava glowing at Ke 0.3, a car's small lamps): their
// frames come out black in every mode. The default ceiling panels (add_default_lights)
// light a scene from above at about 4 W/m^2; `auto` adds them when the scene's own
// emitters give less than a twentieth of their power.
#include "engine/scene/scene.hpp"

#include <string>

namespace wt {

enum class SceneLight {
  Auto,     // the scene's emitters, and the default panels too when those are dim
  Scene,    // the scene's emitters only (none: the default panels, as always)
  Default,  // the default panels only: the scene's emitters are diffuse surfaces
  Both,     // the scene's emitters and the default panels
};

// "auto", "scene", "default", "both"; throws wt::UsageError naming --light otherwise.
SceneLight parse_scene_light(const std::string& text);
const char* to_string(SceneLight light);

// Emitted power in luminance-weighted watts: pi x luminance(Ke) x area for each emitter
// triangle's lit faces, 4 pi x luminance(I) for each point light.
double emitted_power(const Scene& scene);
// The power of the default panels add_default_lights would give a scene of these bounds.
double default_light_power(const Imath::Box3f& bounds);

// The scene's emitters below this share of the default panels' power are dim.
inline constexpr double kDimLightShare = 0.05;

struct LightChoice {
  double power_share = 0;      // the scene's emitted power / the default panels'
  bool default_added = false;  // the default panels were appended (the last object)
  bool scene_emitters_off = false;
  std::string note;  // what was done and why, for the run's report; empty: nothing
};

// Applies `light` to a scene read from a file.
LightChoice apply_scene_light(Scene& scene, SceneLight light);

}  // namespace wt
