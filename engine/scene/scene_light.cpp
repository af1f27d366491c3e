#include "engine/scene/scene_light.hpp"

#include "engine/util/error.hpp"

#include <cmath>
#include <cstdio>

namespace wt {

SceneLight parse_scene_light(const std::string& text) {
  if (text == "auto") return SceneLight::Auto;
  if (text == "scene") return SceneLight::Scene;
  if (text == "default") return SceneLight::Default;
  if (text == "both") return SceneLight::Both;
  throw UsageError("--light '" + text + "': expected auto, scene, default or both");
}

const char* to_string(SceneLight light) {
  switch (light) {
    case SceneLight::Auto: return "auto";
    case SceneLight::Scene: return "scene";
    case SceneLight::Default: return "default";
    case SceneLight::Both: return "both";
  }
  return "auto";
}

double emitted_power(const Scene& scene) {
  constexpr double kPi = 3.14159265358979323846;
  double power = 0;
  for (const Mesh& m : scene.objects) {
    const Material& mat = scene.materials[m.material];
    if (mat.kind != MaterialClass::Emissive) continue;
    const double radiance = luminance(mat.emission);
    if (!(radiance > 0)) continue;
    double area = 0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const V3f& a = m.positions[m.indices[t]];
      const V3f& b = m.positions[m.indices[t + 1]];
      const V3f& c = m.positions[m.indices[t + 2]];
      area += 0.5 * static_cast<double>((b - a).cross(c - a).length());
    }
    power += kPi * radiance * area * (mat.two_sided ? 2.0 : 1.0);
  }
  for (const PointLight& l : scene.point_lights)
    power += 4 * kPi * static_cast<double>(luminance(l.intensity));
  return power;
}

namespace {
// The default panels for a scene of these bounds: a stand-in with the same bounds (the
// panels depend on nothing else), the panels its last object and material.
Scene default_panels(const Imath::Box3f& bounds) {
  Scene s;
  s.materials.emplace_back();
  Mesh m;
  m.positions = {bounds.min, bounds.max};
  s.objects.push_back(std::move(m));
  add_default_lights(s);
  return s;
}
}  // namespace

double default_light_power(const Imath::Box3f& bounds) {
  return emitted_power(default_panels(bounds));
}

LightChoice apply_scene_light(Scene& scene, SceneLight light) {
  LightChoice c;
  // The panels for this scene, built once: their power decides, and they are what is
  // appended.
  Scene stand_in = default_panels(scene.bounds());
  const double own = emitted_power(scene), panels = emitted_power(stand_in);
  c.power_share = panels > 0 ? own / panels : 0;
  const bool has_own = scene.has_emitters() || !scene.point_lights.empty();
  char share[64];
  std::snprintf(share, sizeof(share), "%.3g %%", 100 * c.power_share);
  if (light == SceneLight::Default && has_own) {
    for (const Mesh& m : scene.objects) {
      Material& mat = scene.materials[m.material];
      if (mat.kind != MaterialClass::Emissive) continue;
      mat.kind = MaterialClass::Diffuse;  // its Kd stays
      mat.emission = V3f(0, 0, 0);
    }
    scene.point_lights.clear();
    c.scene_emitters_off = true;
  }
  const bool dim = has_own && c.power_share < kDimLightShare;
  const bool add = !has_own || light == SceneLight::Default ||
                   light == SceneLight::Both || (light == SceneLight::Auto && dim);
  if (add) {
    // add_default_lights adds panels only to a scene without emitters; the choice is
    // made here, so they are appended whatever the scene holds.
    if (stand_in.objects.size() > 1) {
      scene.materials.push_back(stand_in.materials.back());
      Mesh lights = std::move(stand_in.objects.back());
      lights.material = static_cast<std::uint32_t>(scene.materials.size() - 1);
      scene.objects.push_back(std::move(lights));
      c.default_added = true;
    }
  }
  if (!has_own)
    c.note = "the scene has no light of its own: the default ceiling lights are added";
  else if (light == SceneLight::Auto && dim)
    c.note = std::string("the scene's own light is dim (") + share +
             " of the default ceiling lights' power, below " +
             std::to_string(static_cast<int>(100 * kDimLightShare)) +
             " %): the default ceiling lights are added (--light scene renders without "
             "them)";
  else if (light == SceneLight::Default)
    c.note =
        "--light default: the scene's emitters are diffuse, the default ceiling "
        "lights light it";
  else if (light == SceneLight::Both)
    c.note = std::string(
                 "--light both: the default ceiling lights are added to the "
                 "scene's own (") +
             share + " of their power)";
  return c;
}

}  // namespace wt
