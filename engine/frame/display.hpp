#pragma once
// The display model of INTERFACE.md, the one transform used everywhere (AQM, PSNR, PNG,
// y4m): display value = clamp(exposure x linear RGB, 0, 1) per channel; files for people
// hold its sRGB encoding.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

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

// The 8-bit code of display value d: lround(255 x srgb_encode(d)), the same to the bit,
// from the display values where the code steps up (found once, by bisection over the
// floats with that very formula): a table read and a comparison instead of a power and a
// rounding per channel. The code rises by at most 3295 per unit of d (12.92 x 255 at
// the linear part's end), so a bucket of 1/4096 holds at most one step: its code at the
// bucket's start, plus one past the step. d as display_value gives it, [0, 1]; outside
// it (or NaN) d counts as the nearest end (NaN as 0), as display_value would make it.
class Srgb8 {
 public:
  static const Srgb8& table() {
    static const Srgb8 t;
    return t;
  }
  unsigned code(float d) const {
    d = d > 0.0f ? std::min(d, 1.0f) : 0.0f;
    const unsigned base = base_[static_cast<unsigned>(d * kBuckets)];
    return base + (d >= step_[base + 1] ? 1u : 0u);
  }
  // The smallest display value of code k, 1 <= k <= 255.
  float step(unsigned k) const { return step_[k]; }
  static unsigned exact(float d) {
    return static_cast<unsigned>(std::lround(srgb_encode(d) * 255.0f));
  }

 private:
  static constexpr unsigned kBuckets = 4096;
  Srgb8() {
    step_[0] = 0.0f;
    step_[256] = std::numeric_limits<float>::infinity();  // no code past 255
    std::uint32_t lo = 0;  // bit patterns of non-negative floats order as the floats
    for (unsigned k = 1; k <= 255; ++k) {
      std::uint32_t hi = std::bit_cast<std::uint32_t>(1.0f);
      while (lo < hi) {  // the first pattern in [lo, hi] whose code is k or more
        const std::uint32_t mid = lo + (hi - lo) / 2;
        if (exact(std::bit_cast<float>(mid)) >= k)
          hi = mid;
        else
          lo = mid + 1;
      }
      step_[k] = std::bit_cast<float>(lo);
    }
    for (unsigned b = 0; b <= kBuckets; ++b)
      base_[b] = static_cast<std::uint8_t>(exact(static_cast<float>(b) / kBuckets));
  }
  float step_[257];
  std::uint8_t base_[kBuckets + 1];
};

}  // namespace wt
