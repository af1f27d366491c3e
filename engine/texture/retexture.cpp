#include "engine/texture/retexture.hpp"

#include "engine/texture/footprint.hpp"
#include "engine/texture/pattern.hpp"

namespace wt {

RetexturedObjects::RetexturedObjects(const Scene* scene) {
  if (!scene) return;
  by_id_.assign(scene->objects.size() + 1, nullptr);
  bool any = false;
  for (std::size_t k = 0; k < scene->objects.size(); ++k) {
    const Material& m = scene->materials[scene->objects[k].material];
    if (is_retextured(m)) {
      by_id_[k + 1] = &m;
      any = true;
    }
  }
  if (!any) by_id_.clear();
}

V3f primary_albedo(const Material& m, const Camera& camera, double u, double v,
                   float depth, const V3f& n, bool prefilter) {
  if (m.pattern == Pattern::None) return m.diffuse;
  // As the tracer's primary hit: the direction has camera z = 1, so the depth is its t.
  const Imath::V3d d = camera.ray_direction(u, v);
  const V3f dir(static_cast<float>(d.x), static_cast<float>(d.y),
                static_cast<float>(d.z));
  const V3f wi = dir / dir.length();
  const V3f facing = n.dot(wi) < 0.0f ? n : -n;
  const V3f p = pattern_point(m,
                              V3f(static_cast<float>(camera.eye.x + d.x * depth),
                                  static_cast<float>(camera.eye.y + d.y * depth),
                                  static_cast<float>(camera.eye.z + d.z * depth)),
                              facing);
  return prefilter ? albedo_at(m, p, primary_footprint(camera, wi, facing, depth, 1.0f))
                   : albedo_at(m, p);
}

V3f demodulate(const V3f& c, const V3f& albedo) {
  const auto div = [](float x, float a) { return a > 1e-6f ? x / a : 0.0f; };
  return V3f(div(c.x, albedo.x), div(c.y, albedo.y), div(c.z, albedo.z));
}

std::vector<std::uint8_t> antialiased_texture_objects(const Scene& scene,
                                                      bool prefiltered) {
  std::vector<std::uint8_t> by_id;
  if (!prefiltered) return by_id;
  by_id.assign(scene.objects.size() + 1, 0);
  bool any = false;
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    if (is_retextured(scene.materials[scene.objects[k].material])) {
      by_id[k + 1] = 1;
      any = true;
    }
  if (!any) by_id.clear();
  return by_id;
}

}  // namespace wt
