#pragma once
// The display model of INTERFACE.md, the one transform used everywhere (AQM, PSNR, PNG,
// y4m): display value = clamp(exposure x linear RGB, 0, 1) per channel; files for people
// hold its sRGB encoding.
#include <algorithm>
#include <cmath>

namespace wt {

inline float display_value(float linear, float exposure) {
  const float v = exposure * linear;
  return v > 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN goes to 0 as well
}

inline float srgb_encode(float v) {
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

inline float srgb_decode(float e) {
  return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
}

}  // namespace wt
