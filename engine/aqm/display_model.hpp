#pragma once
// INTERFACE.md's display model, the one transform used everywhere: display value =
// clamp(exposure x linear RGB, 0, 1) per channel. The screen emits its black level at
// value 0 and the peak at 1, linear in between, and reflects part of the room's light:
//   L = black + (peak - black) x Y(display values) + reflectance x ambient / pi.
// A real display is never black: without the floor, the metric sees the step from code 0
// to code 1 of 255 as an infinite contrast.
#include <string_view>

#include "engine/aqm/viewing_conditions.hpp"
#include "engine/frame/display.hpp"
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

namespace wt {

// Rec. 709 luminance weights of the display primaries.
inline constexpr float kLumaR = 0.2126f;
inline constexpr float kLumaG = 0.7152f;
inline constexpr float kLumaB = 0.0722f;

// Share of the ambient illuminance a screen reflects towards the viewer (a matte LCD).
inline constexpr double kScreenReflectance = 0.01;

// Luminance reflected by the screen from `ambient_lux` (a Lambertian reflector).
double reflected_luminance(double ambient_lux);

struct DisplayModel {
  float exposure = 1;
  float peak = 100;    // cd/m^2 at display value 1 (the black level included)
  float black = 0.1f;  // cd/m^2 emitted at display value 0
  float reflected = 0; // cd/m^2 of ambient light reflected by the screen

  static DisplayModel of(const ViewingConditions& v);
  // Luminance in cd/m^2 of one pixel as the viewer sees it.
  float luminance(const V3f& rgb) const {
    const float y = kLumaR * display_value(rgb.x, exposure) +
                    kLumaG * display_value(rgb.y, exposure) +
                    kLumaB * display_value(rgb.z, exposure);
    return black + reflected + (peak - black) * y;
  }
};

// Throws wt::Error naming `what`, the pixel and the value at the first NaN or Inf (the
// clamp would silently turn +Inf into white and NaN into anything).
void require_finite(const Plane<V3f>& image, std::string_view what);
void require_finite(const Plane<V2f>& velocity, std::string_view what);

}  // namespace wt
