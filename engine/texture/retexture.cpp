#include "engine/texture/retexture.hpp"

#include "engine/frame/subpixel_pattern.hpp"
#include "engine/texture/footprint.hpp"
#include "engine/texture/pattern.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

RetexturedObjects::RetexturedObjects(const Scene* scene) {
  if (!scene) return;
  by_id_.assign(scene->objects.size() + 1, nullptr);
  image_.assign(scene->objects.size() + 1, 0);
  bool any = false;
  for (std::size_t k = 0; k < scene->objects.size(); ++k) {
    const Material& m = scene->materials[scene->objects[k].material];
    if (is_retextured(m)) {
      by_id_[k + 1] = &m;
      any = true;
    } else if (is_image_retextured(m, scene->objects[k])) {
      image_[k + 1] = 1;
      any = any_image_ = true;
    }
  }
  if (!any) {
    by_id_.clear();
    image_.clear();
  }
}

namespace {

// The reference's samples of a pixel on the plane that its centre sample hits: each
// sample's ray meets the plane, and its pattern is filtered over a footprint (a
// sample spacing of 1 / sqrt(n) pixels for n samples, as the reference gives them). The
// first four (the rooks) are refined to all sixteen where they differ by more than the
// reference's contrast, on its refinement scale (the root of the clamped value; here of
// the albedo, the shading being common to all).
V3f reference_albedo(const Material& m, const Camera& camera, double u, double v,
                     const Imath::V3d& point, const V3f& facing, const V3f& centre_wi,
                     float centre_depth) {
  const SubpixelPattern& sp = reference_subpixel_pattern();
  const Imath::V3d n(facing.x, facing.y, facing.z);
  constexpr int first = SubpixelPattern::kRooks, all = SubpixelPattern::kCount;
  const float first_spacing = 1.0f / std::sqrt(static_cast<float>(first));
  const float all_spacing = 1.0f / std::sqrt(static_cast<float>(all));
  // One footprint per sample spacing, the centre's: across a pixel a sample's direction
  // and depth change it by about a pixel over the focal length (0.2 % at 640 pixels),
  // and computing it was a third of the re-texturing's cost.
  const Footprint first_footprint =
      primary_footprint(camera, centre_wi, facing, centre_depth, first_spacing);
  const double plane = n.dot(point - camera.eye);
  const double x0 = std::floor(u), y0 = std::floor(v);
  // The pattern's filter per footprint, prepared once for the samples that share it.
  const PatternFilter first_filter(m, first_footprint);
  // Sample k's point on the plane, where its pattern is read.
  auto sample_point = [&](int k) {
    const V2f o = sp.offsets[static_cast<std::size_t>(k)];
    const Imath::V3d d = camera.ray_direction(x0 + static_cast<double>(o.x),
                                              y0 + static_cast<double>(o.y));
    const double along = n.dot(d);
    double t = along != 0.0 ? plane / along : 0.0;
    // A sample that misses the plane (it grazes the horizon) reads the centre's point.
    if (!(t > 0.0) || !std::isfinite(t)) t = (point - camera.eye).dot(camera.forward());
    const V3f p(static_cast<float>(camera.eye.x + d.x * t),
                static_cast<float>(camera.eye.y + d.y * t),
                static_cast<float>(camera.eye.z + d.z * t));
    return pattern_point(m, p, facing);
  };
  static_assert(all <= PatternFilter::kMaxPoints);
  V3f points[all], albedos[all];
  for (int k = 0; k < first; ++k) points[k] = sample_point(k);
  first_filter.albedos(points, first, albedos);
  V3f sum(0, 0, 0), lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
  for (int k = 0; k < first; ++k) {
    const V3f a = albedos[k];
    sum += a;
    const V3f r(std::sqrt(std::clamp(a.x, 0.0f, 1.0f)),
                std::sqrt(std::clamp(a.y, 0.0f, 1.0f)),
                std::sqrt(std::clamp(a.z, 0.0f, 1.0f)));
    lo = V3f(std::min(lo.x, r.x), std::min(lo.y, r.y), std::min(lo.z, r.z));
    hi = V3f(std::max(hi.x, r.x), std::max(hi.y, r.y), std::max(hi.z, r.z));
  }
  const V3f range = hi - lo;
  if (!(std::max({range.x, range.y, range.z}) > SubpixelPattern::kRefineContrast))
    return sum / static_cast<float>(first);
  // Only a refined pixel needs the smaller samples' footprint.
  const Footprint all_footprint =
      primary_footprint(camera, centre_wi, facing, centre_depth, all_spacing);
  const PatternFilter all_filter(m, all_footprint);
  for (int k = first; k < all; ++k) points[k] = sample_point(k);
  all_filter.albedos(points + first, all - first, albedos + first);
  for (int k = first; k < all; ++k) sum += albedos[k];
  return sum / static_cast<float>(all);
}

}  // namespace

V3f primary_albedo(const Material& m, const Camera& camera, double u, double v,
                   float depth, const V3f& n, bool prefilter) {
  if (m.pattern == Pattern::None) return m.diffuse;
  // As the tracer's primary hit: the direction has camera z = 1, so the depth is its t.
  const Imath::V3d d = camera.ray_direction(u, v);
  const V3f dir(static_cast<float>(d.x), static_cast<float>(d.y),
                static_cast<float>(d.z));
  const V3f wi = dir / dir.length();
  const V3f facing = n.dot(wi) < 0.0f ? n : -n;
  if (prefilter)
    return reference_albedo(m, camera, u, v, camera.eye + d * static_cast<double>(depth),
                            facing, wi, depth);
  return albedo_at(m, pattern_point(m,
                                    V3f(static_cast<float>(camera.eye.x + d.x * depth),
                                        static_cast<float>(camera.eye.y + d.y * depth),
                                        static_cast<float>(camera.eye.z + d.z * depth)),
                                    facing));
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
    if (is_retextured(scene.materials[scene.objects[k].material]) ||
        is_image_retextured(scene.materials[scene.objects[k].material],
                            scene.objects[k])) {
      by_id[k + 1] = 1;
      any = true;
    }
  if (!any) by_id.clear();
  return by_id;
}

}  // namespace wt
