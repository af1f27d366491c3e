#pragma once
// The shading of a derived frame's re-traced diffuse hits, taken from its two keyframes
// (engine/trace/shading_lookup.hpp says why). A hit point is projected into each
// keyframe; the keyframe's pixel centres around it that show the same surface (the same
// object, a normal on the same side, the depth the point has there within a tolerance
// plus the surface's slope) are interpolated bilinearly; the two keyframes are weighed
// by the frame's time between them, as the blend weighs them. A point that neither
// keyframe's pixels show is looked up among the points their own mirror and glass rays
// hit (Frame::reflections, engine/warp/keyframe_reflections.hpp), weighed the same way. A
// point that neither keyframe saw (hidden, outside the view, seen from its other side) is
// looked up among the segment's middle frame's records where they are given (the diffuse
// hits its own mirror and glass rays shaded, then its traced pixels:
// engine/warp/middle_frame_records.hpp), else shaded by the tracer as before. The derived
// frame's own traced diffuse pixels (primary(): its edges and holes) take the keyframes'
// pixels that show their point the same way, then the middle frame's traced pixels'
// records: what neither keyframe saw, the middle frame traced once for the whole segment.
//
// The keyframes' shading planes carry what the warp carries (warp_shading): the colour
// over the albedo on re-textured surfaces, whose albedo the tracer then takes over the
// secondary ray's own footprint; the colour elsewhere.
#include "engine/frame/frame.hpp"
#include "engine/texture/retexture.hpp"
#include "engine/trace/shading_lookup.hpp"
#include "engine/warp/forward_warp.hpp"
#include "engine/warp/keyframe_reflections.hpp"

#include <atomic>
#include <cstdint>

namespace wt {

struct KeyframeShadingOptions {
  // A pixel centre lies on the point's surface when its depth is within this share of
  // the point's depth in that keyframe, plus the surface's depth change over a pixel.
  float depth_tolerance = 0.01f;
  // ... and its normal within this cosine of the point's.
  float min_normal_cosine = 0.95f;
  // Whether the keyframes' reflections (Frame::reflections) serve the points their
  // pixels do not show (false: those are shaded; the bench's comparison).
  bool reflections = true;
  // Whether the derived frame's traced diffuse pixels (primary()) take their shading
  // from the keyframes' pixels that show their point, as the warp does (false: from the
  // middle frame's records only, else shaded; the bench's row `hybrid-traced-shaded`).
  bool primary_from_keyframes = true;
};

class KeyframeShading final : public ShadingLookup {
 public:
  // key_a, key_b: the segment's keyframes; time: the frame's place between them (0 at
  // key_a). options: the warp's, as the keyframes' shading planes were made with them
  // (warp_shading); a keyframe without a shading plane of its size serves only the
  // surfaces that are not re-textured, from its colour.
  // middle (may be null): the records of the segment's middle frame's traced pixels;
  // middle_reflections (may be null): the diffuse hits its mirror and glass rays shaded,
  // which serve the secondary hits only (they had the tracer's secondary light samples).
  KeyframeShading(const Frame& key_a, const Frame& key_b, double time,
                  const WarpOptions& options, const KeyframeShadingOptions& lookup = {},
                  const KeyframeReflections* middle = nullptr,
                  const KeyframeReflections* middle_reflections = nullptr);

  bool lookup(std::uint32_t id, const V3f& p, const V3f& n, float footprint, V3f& shading,
              bool& times_albedo) const override;
  // From the keyframes' reflections only (their pixels show the reflection too).
  bool diffuse_part(std::uint32_t id, const V3f& p, const V3f& n, float footprint,
                    V3f& shading) const override;
  // A traced pixel's point: from the keyframes' pixels that show it (with
  // primary_from_keyframes), else from the middle frame's records (a hole of the derived
  // frame is mostly what neither keyframe's pixels show); the middle frame's own mirror
  // and glass hits do not serve it (they had the secondary light samples).
  bool primary(std::uint32_t id, const V3f& p, const V3f& n, float footprint,
               V3f& shading, bool& times_albedo) const override;

  // Traced diffuse pixels (primary()) asked for and those the middle frame's records
  // held.
  std::uint64_t primary_asked() const {
    return primary_asked_.load(std::memory_order_relaxed);
  }
  std::uint64_t primary_found() const {
    return primary_found_.load(std::memory_order_relaxed);
  }
  // ... and those the keyframes' pixels held.
  std::uint64_t primary_from_keyframes() const {
    return primary_from_keyframes_.load(std::memory_order_relaxed);
  }
  // Lookups asked for, those a keyframe held, and of those, the ones its reflections
  // held (statistics: relaxed counters).
  std::uint64_t asked() const { return asked_.load(std::memory_order_relaxed); }
  std::uint64_t found() const { return found_.load(std::memory_order_relaxed); }
  std::uint64_t found_in_reflections() const {
    return reflected_.load(std::memory_order_relaxed);
  }
  // ... and those the segment's middle frame held (its mirror and glass hits, or its
  // traced pixels).
  std::uint64_t found_in_middle() const {
    return from_middle_.load(std::memory_order_relaxed);
  }

 private:
  struct Key {
    const Frame* frame = nullptr;
    const Plane<V3f>* shading = nullptr;  // the demodulated plane, else null
    float weight = 0;
  };
  bool sample(const Key& key, std::uint32_t id, const V3f& p, const V3f& n,
              bool demodulated, V3f& out) const;
  // The two keyframes' pixels that show p, weighed by the frame's time (times_albedo:
  // the value is the shading over the albedo, as on re-textured surfaces).
  bool keyframe_pixels(std::uint32_t id, const V3f& p, const V3f& n, V3f& shading,
                       bool& times_albedo) const;
  // The values the two keyframes gave (seen[k]: keyframe k gave one), weighed by the
  // frame's time; false where neither did.
  bool weigh(const V3f (&value)[2], const bool (&seen)[2], V3f& shading) const;
  // The keyframes' reflections at p, weighed by the frame's time.
  bool from_reflections(std::uint32_t id, const V3f& p, const V3f& n, float footprint,
                        V3f& shading) const;
  // The middle frame's mirror and glass hits at p, else its traced pixels' records.
  bool from_middle(std::uint32_t id, const V3f& p, const V3f& n, float footprint,
                   V3f& shading) const;

  Key keys_[2];
  RetexturedObjects retexture_;
  bool images_demodulated_ = false;
  KeyframeShadingOptions options_;
  const KeyframeReflections* middle_ = nullptr;
  const KeyframeReflections* middle_reflections_ = nullptr;
  mutable std::atomic<std::uint64_t> asked_{0}, found_{0}, reflected_{0}, from_middle_{0};
  mutable std::atomic<std::uint64_t> primary_asked_{0}, primary_found_{0},
      primary_from_keyframes_{0};
};

}  // namespace wt
