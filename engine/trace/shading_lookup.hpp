#pragma once
// What a re-traced ray may take from frames already traced instead of shading a hit.
// The diffuse shading of a point does not depend on the ray that finds it (the direct
// light's samples and the indirect light are fixed per point: direct_light.hpp), so
// where a keyframe saw the point that a mirror or glass ray of a derived frame hits, its
// pixel holds the answer. Shading such a hit costs its shadow rays; looking it up, a
// projection (issue 19: two thirds of a derived frame's re-tracing on the atrium).
#include "engine/scene/scene.hpp"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wt {

// A diffuse point a keyframe's mirror or glass ray hit and shaded: what a derived frame's
// ray that hits near it may take instead of its own shadow rays (KeyframeReflections).
// 32 bytes, as a keyframe keeps tens of thousands: the normal in the octahedral map at 16
// bits an axis (about 0.005 degrees), the shading in half floats (0.05 %).
struct SecondaryHit {
  SecondaryHit() = default;
  // n: the unit shading normal, facing the ray that hit the point; shading: the radiance
  // it leaves with over its diffuse albedo.
  SecondaryHit(const V3f& p, const V3f& n, std::uint32_t object, float footprint_size,
               const V3f& shading);
  V3f normal() const;
  V3f shading() const;

  V3f position;
  // The ray's footprint there: the side of a square of its area (the geometric mean of
  // its differential's two steps), about the distance to the hits of the neighbouring
  // pixels' rays. (The longer step overstates it where a ray grazes a surface: by 2 m on
  // a plinth's top seen edge-on from the atrium's mirror.)
  float footprint = 0;
  std::uint32_t id = 0;  // Scene::objects index + 1
  std::int16_t octahedral[2] = {0, 0};
  Imath::half radiance[3];
  std::uint16_t unused = 0;  // every byte set: records compare bit for bit
};
using SecondaryHits = std::vector<SecondaryHit>;

// How a trace collects a frame's secondary hits (engine/trace/tracer.cpp): tile by tile
// (kSecondaryHitTile pixels square, each tile's at most kTileSecondaryHits), a band of
// kSecondaryHitBandTileRows tile rows apart before they join the list; and the bytes
// such a band holds in a width-wide frame (each tile's list grown by doubling).
inline constexpr int kSecondaryHitTile = 16;
inline constexpr std::size_t kTileSecondaryHits =
    2 * static_cast<std::size_t>(kSecondaryHitTile * kSecondaryHitTile);
inline constexpr int kSecondaryHitBandTileRows = 4;
inline std::size_t secondary_hits_band_bytes(int width) {
  const std::size_t tiles_x =
      static_cast<std::size_t>(std::max(width, 0) + kSecondaryHitTile - 1) /
      kSecondaryHitTile;
  return tiles_x * kSecondaryHitBandTileRows * 2 * kTileSecondaryHits *
         sizeof(SecondaryHit);
}

namespace detail {
inline float sign_of(float v) { return v < 0.0f ? -1.0f : 1.0f; }
}  // namespace detail

inline SecondaryHit::SecondaryHit(const V3f& p, const V3f& n, std::uint32_t object,
                                  float footprint_size, const V3f& shading)
    : position(p), footprint(footprint_size), id(object) {
  const float l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
  // A normal that is not a direction leaves the record without a footprint: unused.
  if (!(l1 > 0.0f) || !std::isfinite(l1)) footprint = 0.0f;
  float u = l1 > 0.0f ? n.x / l1 : 0.0f, v = l1 > 0.0f ? n.y / l1 : 0.0f;
  if (n.z < 0.0f) {  // the lower half folded over the diagonals
    const float fu = (1.0f - std::abs(v)) * detail::sign_of(u);
    v = (1.0f - std::abs(u)) * detail::sign_of(v);
    u = fu;
  }
  const auto q = [](float c) {
    return static_cast<std::int16_t>(std::lround(std::clamp(c, -1.0f, 1.0f) * 32767.0f));
  };
  octahedral[0] = q(u);
  octahedral[1] = q(v);
  radiance[0] = Imath::half(shading.x);
  radiance[1] = Imath::half(shading.y);
  radiance[2] = Imath::half(shading.z);
}

inline V3f SecondaryHit::normal() const {
  float u = static_cast<float>(octahedral[0]) / 32767.0f;
  float v = static_cast<float>(octahedral[1]) / 32767.0f;
  const float z = 1.0f - std::abs(u) - std::abs(v);
  if (z < 0.0f) {
    const float fu = (1.0f - std::abs(v)) * detail::sign_of(u);
    v = (1.0f - std::abs(u)) * detail::sign_of(v);
    u = fu;
  }
  return V3f(u, v, z).normalized();
}

inline V3f SecondaryHit::shading() const {
  return V3f(static_cast<float>(radiance[0]), static_cast<float>(radiance[1]),
             static_cast<float>(radiance[2]));
}

class ShadingLookup {
 public:
  virtual ~ShadingLookup() = default;
  // The shading the frames hold for object `id` (Scene::objects index + 1) at world
  // point p, whose unit shading normal n faces the ray and whose ray's footprint there
  // is `footprint` (SecondaryHit::footprint; 0: unknown): the radiance it leaves with,
  // or, with times_albedo set, that radiance over its diffuse albedo (the caller
  // multiplies by the albedo over its own footprint: patterns and texture maps). False
  // where no frame saw that point on that side.
  virtual bool lookup(std::uint32_t id, const V3f& p, const V3f& n, float footprint,
                      V3f& shading, bool& times_albedo) const = 0;
  // The same for the faint diffuse part of a mirror or glass object (`id`) at p: its
  // shading over its albedo (the caller multiplies by the albedo). The frames' pixels of
  // such a surface show its reflection as well: only their records hold this part.
  virtual bool diffuse_part(std::uint32_t /*id*/, const V3f& /*p*/, const V3f& /*n*/,
                            float /*footprint*/, V3f& /*shading*/) const {
    return false;
  }
  // The shading of a diffuse point that a primary ray hits (object `id`, unit shading
  // normal n facing the ray, the pixel's footprint there), as lookup() gives it (with
  // times_albedo: over its albedo): what the frames traced near this one hold of it (a
  // derived frame's traced pixels: its keyframes' pixels that show the point, else the
  // traced pixels of its segment's middle frame, engine/warp/middle_frame_records.hpp),
  // or false. Asked only of surfaces whose light is view-independent (no highlight, no
  // emission).
  virtual bool primary(std::uint32_t /*id*/, const V3f& /*p*/, const V3f& /*n*/,
                       float /*footprint*/, V3f& /*shading*/,
                       bool& /*times_albedo*/) const {
    return false;
  }
};

}  // namespace wt
