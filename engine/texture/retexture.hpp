#pragma once
// Re-texturing, the project's largest departure from the paper (README, "the warp
// stage"): on a diffuse surface with a pattern, the colour the tracer gives is exactly
// albedo x shading, so a warp carries the shading alone (colour / albedo) and evaluates
// the pattern anew at each destination pixel over that pixel's own footprint. A pattern
// near a pixel's size cannot be resampled from another view (it comes out blurred, or as
// another moire), while its value is a closed form of the point and the footprint.
//
// This file is the one home of the rule "what is re-textured": the warp demodulates and
// re-modulates by it, and the filter passes such (already antialiased) surfaces through.
// The albedo of a primary sample is computed here from the G-buffer alone, by the same
// functions the tracer calls, so that the two agree bit for bit.
#include "engine/scene/camera.hpp"
#include "engine/scene/scene.hpp"

#include <cstdint>
#include <vector>

namespace wt {

// A pattern on a diffuse surface: its colour is exactly albedo x shading.
inline bool is_retextured(const Material& m) {
  return m.pattern != Pattern::None && m.kind == MaterialClass::Diffuse;
}

// An image texture map on a diffuse surface with texture coordinates: its colour is
// exactly albedo x shading as well, but the albedo needs the hit's triangle, which the
// G-buffer does not keep: a primary ray through the pixel centre finds it
// (WarpOptions::image_albedo), the value the tracer gave that pixel.
inline bool is_image_retextured(const Material& m, const Mesh& mesh) {
  return m.diffuse_map >= 0 && m.kind == MaterialClass::Diffuse && !mesh.texcoords.empty();
}

// The re-textured material of each object id of a scene (null: its colour is warped as it
// is, or the object has an image map: image()). Empty when the scene has neither, so that
// a scene without them pays nothing.
class RetexturedObjects {
 public:
  RetexturedObjects() = default;
  explicit RetexturedObjects(const Scene* scene);
  bool empty() const { return by_id_.empty(); }
  const Material* operator[](std::uint32_t id) const {
    return id < by_id_.size() ? by_id_[id] : nullptr;
  }
  // Whether object `id` has an image texture map (is_image_retextured).
  bool image(std::uint32_t id) const { return id < image_.size() && image_[id] != 0; }
  bool any_image() const { return any_image_; }

 private:
  std::vector<const Material*> by_id_;
  std::vector<std::uint8_t> image_;
  bool any_image_ = false;
};

// The albedo the tracer gives the primary sample through image point (u, v) of `camera`
// that hits a surface with unit normal n at `depth` (camera z) - the pattern filtered
// over that pixel's footprint when `prefilter` - computed from the G-buffer alone,
// without a ray.
V3f primary_albedo(const Material& m, const Camera& camera, double u, double v,
                   float depth, const V3f& n, bool prefilter);

// colour / albedo per channel; a channel without albedo has no shading to carry.
V3f demodulate(const V3f& color, const V3f& albedo);

// Per object id (non-zero: yes) the objects whose pixels the tracer has antialiased: the
// re-textured ones when the tracer prefilters patterns
// (TraceOptions::prefilter_textures), none otherwise; the filter passes their interiors
// through. Empty when there are none.
std::vector<std::uint8_t> antialiased_texture_objects(const Scene& scene,
                                                      bool prefiltered);

}  // namespace wt
