#pragma once
// Measures of what the filter does to a walkthrough, shared by its tests and its
// benchmark: display-referred PSNR (INTERFACE.md, "Display model") and temporal flicker
// (the frame-to-frame change of a surface point followed along the pixel flow), both over
// the pixels of a mask.
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"
#include "engine/warp/pixel_flow.hpp"

#include <cstdint>

namespace wt {

// PSNR of the sRGB-encoded clamp(exposure x rgb, 0, 1) on a 0..1 scale, over the pixels
// where mask != 0 (all when null); 99 dB when they agree exactly, 0 when none is used.
double display_psnr(const Plane<V3f>& reference, const Plane<V3f>& test,
                    const Plane<std::uint8_t>* mask, float exposure = 1.0f);

// Mean absolute change of the sRGB-encoded display value (0..1, the mean of the three
// channels) between a(p) and b read bilinearly at p + flow(p), over the pixels where the
// flow is valid and mask != 0 (all when null).
double flicker(const Plane<V3f>& a, const Plane<V3f>& b, const PixelFlow& flow_a_to_b,
               const Plane<std::uint8_t>* mask, float exposure = 1.0f);

// Share of the mask's pixels (all when null) with value >= threshold.
double share_at_least(const Plane<float>& values, float threshold,
                      const Plane<std::uint8_t>* mask);

}  // namespace wt
