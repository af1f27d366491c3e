#pragma once
// INTERFACE.md's display model, the one transform used everywhere: display value =
// clamp(exposure x linear RGB, 0, 1) per channel, emitted as linear light x peak
// luminance.
#include <string_view>

#include "engine/frame/display.hpp"
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

namespace wt {

// Rec. 709 luminance weights of the display primaries.
inline constexpr float kLumaR = 0.2126f;
inline constexpr float kLumaG = 0.7152f;
inline constexpr float kLumaB = 0.0722f;

// Luminance in cd/m^2 of one pixel as displayed.
inline float displayed_luminance(const V3f& rgb, float exposure, float peak) {
  return peak * (kLumaR * display_value(rgb.x, exposure) +
                 kLumaG * display_value(rgb.y, exposure) +
                 kLumaB * display_value(rgb.z, exposure));
}

// Throws wt::Error naming `what`, the pixel and the value at the first NaN or Inf (the
// clamp would silently turn +Inf into white and NaN into anything).
void require_finite(const Plane<V3f>& image, std::string_view what);
void require_finite(const Plane<V2f>& velocity, std::string_view what);

}  // namespace wt
