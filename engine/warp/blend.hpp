#pragma once
// Compositing two warped keyframes (PLAN.md, "Blending two warps"): where both see the
// same surface (the depth test of depth_test.hpp at the pixel centre) their colours are
// averaged, weighted by each sample's confidence and by its keyframe's closeness in
// time; otherwise the nearer surface wins. Where neither has a sample, a hole; and where
// only one has, but the other's footprint holds a nearer surface there (a surface seen up
// close, stretched past the splat's clamp), a hole too: the sample would show what that
// surface hides.
#include "engine/frame/frame.hpp"
#include "engine/warp/depth_test.hpp"
#include "engine/warp/forward_warp.hpp"

#include <cstdint>

namespace wt {

struct BlendOptions {
  DepthTolerance tolerance;
  int threads = 2;
};

// time: where the frame lies between keyframe a (0) and keyframe b (1). Writes color,
// depth, id, material and normal of `out` (sized like the warps; traced is left alone)
// and returns the hole mask: 1 where neither warp covers the pixel or the one that does
// is hidden (there `out` holds black, +inf depth, id 0).
// Whether neither warp can show pixel i: neither covers it, or the one that does lies
// behind a surface whose footprint reaches the pixel in the other.
bool shown_by_neither(const WarpedImage& a, const WarpedImage& b, std::size_t i,
                      const DepthTolerance& tolerance);

// How the blend composes pixel i that is not a hole: whether both warps' colours are
// mixed (both show one surface) and a's share then, and the warp whose depth, id,
// material and normal the pixel takes (and, unmixed, its colour). time_a and time_b:
// each keyframe's closeness in time (1 - t and t).
struct BlendPick {
  bool mixed = false;
  float weight_a = 1.0f;
  const WarpedImage* pick = nullptr;
};
BlendPick blend_pick(const WarpedImage& a, const WarpedImage& b, std::size_t i,
                     float time_a, float time_b, const DepthTolerance& tolerance);

Plane<std::uint8_t> blend(const WarpedImage& a, const WarpedImage& b, double time,
                          Frame& out, const BlendOptions& options = {});

}  // namespace wt
