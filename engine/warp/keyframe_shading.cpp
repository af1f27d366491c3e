#include "engine/warp/keyframe_shading.hpp"

#include "engine/frame/bilinear_corners.hpp"
#include "engine/frame/surface_match.hpp"
#include "engine/warp/keyframe_reflections.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

KeyframeShading::KeyframeShading(const Frame& key_a, const Frame& key_b, double time,
                                 const WarpOptions& options,
                                 const KeyframeShadingOptions& lookup,
                                 const KeyframeReflections* middle,
                                 const KeyframeReflections* middle_reflections)
    : retexture_(options.textures),
      // warp_shading demodulates image-mapped surfaces only with the tracer's albedo.
      images_demodulated_(static_cast<bool>(options.image_albedo)),
      options_(lookup),
      middle_(middle),
      middle_reflections_(middle_reflections) {
  const float t =
      std::isfinite(time) ? static_cast<float>(std::clamp(time, 0.0, 1.0)) : 0.5f;
  const Frame* frames[2] = {&key_a, &key_b};
  const float weights[2] = {1.0f - t, t};
  for (int k = 0; k < 2; ++k) {
    const Frame& f = *frames[k];
    keys_[k].frame = &f;
    keys_[k].weight = weights[k];
    if (f.shading.width() == f.width() && f.shading.height() == f.height())
      keys_[k].shading = &f.shading;
  }
}

bool KeyframeShading::sample(const Key& key, std::uint32_t id, const V3f& p, const V3f& n,
                             bool demodulated, V3f& out) const {
  const Frame& f = *key.frame;
  const Plane<V3f>* values = demodulated ? key.shading : &f.color;
  if (!values) return false;
  double z = 0;
  const Imath::V2d uv = f.camera.project(Imath::V3d(p.x, p.y, p.z), &z);
  const int w = f.width(), h = f.height();
  // Outside the image by more than a pixel, behind the camera, or not a number.
  if (!(z > 0) || !(uv.x > -1.0 && uv.x < w + 1.0 && uv.y > -1.0 && uv.y < h + 1.0))
    return false;
  const auto depth = static_cast<float>(z);
  V3f sum(0, 0, 0);
  float weight = 0;
  for_bilinear_corners(uv.x, uv.y, w, h, [&](int x, int y, float wgt) {
    if (f.id(x, y) != id) return;
    if (!(f.normal(x, y).dot(n) >= options_.min_normal_cosine)) return;  // or NaN
    const float d = f.depth(x, y);
    if (is_background(d) ||
        std::abs(d - depth) > options_.depth_tolerance * depth + surface_slope(f, x, y))
      return;
    sum += (*values)(x, y) * wgt;
    weight += wgt;
  });
  if (!(weight > 1e-6f)) return false;
  out = sum / weight;
  return true;
}

bool KeyframeShading::weigh(const V3f (&value)[2], const bool (&seen)[2],
                            V3f& shading) const {
  if (!seen[0] && !seen[1]) return false;
  const float total =
      (seen[0] ? keys_[0].weight : 0.0f) + (seen[1] ? keys_[1].weight : 0.0f);
  if (seen[0] && seen[1] && total > 0.0f)
    shading = (value[0] * keys_[0].weight + value[1] * keys_[1].weight) / total;
  else
    shading = seen[0] ? value[0] : value[1];
  return true;
}

bool KeyframeShading::from_reflections(std::uint32_t id, const V3f& p, const V3f& n,
                                       float footprint, V3f& shading) const {
  if (!options_.reflections) return false;
  V3f value[2];
  bool seen[2] = {false, false};
  const KeyframeReflections* r[2] = {keys_[0].frame->reflections.get(),
                                     keys_[1].frame->reflections.get()};
  KeyframeReflections::Cells cells;
  if (KeyframeReflections::cells_around(p, footprint, cells)) {
    // Both keyframes' cells on their way before either is read.
    for (const KeyframeReflections* k : r)
      if (k) k->prefetch(cells);
    for (int k = 0; k < 2; ++k) seen[k] = r[k] && r[k]->sample(id, cells, p, n, value[k]);
  } else {
    for (int k = 0; k < 2; ++k)
      seen[k] = r[k] && r[k]->sample(id, p, n, footprint, value[k]);
  }
  return weigh(value, seen, shading);
}

bool KeyframeShading::diffuse_part(std::uint32_t id, const V3f& p, const V3f& n,
                                   float footprint, V3f& shading) const {
  return from_reflections(id, p, n, footprint, shading) ||
         (middle_reflections_ &&
          middle_reflections_->sample(id, p, n, footprint, shading));
}

bool KeyframeShading::from_middle(std::uint32_t id, const V3f& p, const V3f& n,
                                  float footprint, V3f& shading) const {
  return (middle_reflections_ &&
          middle_reflections_->sample(id, p, n, footprint, shading)) ||
         (middle_ && middle_->sample(id, p, n, footprint, shading));
}

bool KeyframeShading::primary(std::uint32_t id, const V3f& p, const V3f& n,
                              float footprint, V3f& shading, bool& times_albedo) const {
  primary_asked_.fetch_add(1, std::memory_order_relaxed);
  if (options_.primary_from_keyframes &&
      keyframe_pixels(id, p, n, shading, times_albedo)) {
    primary_from_keyframes_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  if (!middle_ || !middle_->sample(id, p, n, footprint, shading)) return false;
  times_albedo = true;  // a record: the shading over the albedo
  primary_found_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

bool KeyframeShading::keyframe_pixels(std::uint32_t id, const V3f& p, const V3f& n,
                                      V3f& shading, bool& times_albedo) const {
  const bool image = retexture_.image(id);
  const bool demodulated = retexture_[id] != nullptr || image;
  // An image map's colour is demodulated in the keyframes only with the tracer's albedo;
  // without it the keyframe's colour holds its own footprint's texels: not taken.
  if (image && !images_demodulated_) return false;
  V3f value[2];
  bool seen[2] = {false, false};
  for (int k = 0; k < 2; ++k) seen[k] = sample(keys_[k], id, p, n, demodulated, value[k]);
  if (!weigh(value, seen, shading)) return false;
  times_albedo = demodulated;
  return true;
}

bool KeyframeShading::lookup(std::uint32_t id, const V3f& p, const V3f& n,
                             float footprint, V3f& shading, bool& times_albedo) const {
  asked_.fetch_add(1, std::memory_order_relaxed);
  // A record (the keyframes' reflections, the middle frame's traced pixels) is the
  // shading over the albedo, whatever the surface.
  bool reflected = false, middle = false;
  if (!keyframe_pixels(id, p, n, shading, times_albedo)) {
    reflected = from_reflections(id, p, n, footprint, shading);
    // The middle frame's own mirror and glass hits first: the same kind of shading.
    middle = !reflected && from_middle(id, p, n, footprint, shading);
    if (!reflected && !middle) return false;
    times_albedo = true;
  }
  found_.fetch_add(1, std::memory_order_relaxed);
  if (reflected) reflected_.fetch_add(1, std::memory_order_relaxed);
  if (middle) from_middle_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

}  // namespace wt
