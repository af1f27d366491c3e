// The 8-bit sRGB encoder of the PNG writer (engine/frame/display.hpp, Srgb8) against the
// formula it replaces, lround(255 x srgb_encode(d)): at every float next to each of its
// 255 steps, at a spread of all floats in [0, 1], and at the ends.
#include "engine/frame/display.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>

namespace wt {
namespace {

TEST(Srgb8, GivesTheFormulasCodeForEveryFloatNearItsSteps) {
  const Srgb8& t = Srgb8::table();
  for (unsigned k = 1; k <= 255; ++k) {
    const float s = t.step(k);
    ASSERT_EQ(Srgb8::exact(s), k) << "step " << k;
    if (k > 1) {
      ASSERT_LT(t.step(k - 1), s);
    }
    const auto bits = std::bit_cast<std::uint32_t>(s);
    for (std::uint32_t b = bits > 4096 ? bits - 4096 : 0; b <= bits + 4096; ++b) {
      const float d = std::bit_cast<float>(b);
      if (d > 1.0f) break;
      ASSERT_EQ(t.code(d), Srgb8::exact(d)) << "d = " << d << " near step " << k;
    }
  }
}

TEST(Srgb8, GivesTheFormulasCodeAcrossZeroToOne) {
  const Srgb8& t = Srgb8::table();
  const std::uint32_t one = std::bit_cast<std::uint32_t>(1.0f);
  // Every 61st float (a prime stride: every low-bit pattern is visited), the denormals
  // and the ends.
  for (std::uint32_t b = 0; b <= one; b += 61) {
    const float d = std::bit_cast<float>(b);
    ASSERT_EQ(t.code(d), Srgb8::exact(d)) << "d = " << d;
  }
  for (float d : {0.0f, std::numeric_limits<float>::denorm_min(),
                  std::numeric_limits<float>::min(), 0.0031308f, 0.5f, 0.99999994f, 1.0f})
    EXPECT_EQ(t.code(d), Srgb8::exact(d)) << "d = " << d;
  EXPECT_EQ(t.code(0.0f), 0u);
  EXPECT_EQ(t.code(1.0f), 255u);
  // As the writer feeds it: display values of NaN, infinities and HDR values.
  EXPECT_EQ(t.code(display_value(std::numeric_limits<float>::quiet_NaN(), 1.0f)), 0u);
  EXPECT_EQ(t.code(display_value(std::numeric_limits<float>::infinity(), 1.0f)), 255u);
  EXPECT_EQ(t.code(display_value(-std::numeric_limits<float>::infinity(), 1.0f)), 0u);
  EXPECT_EQ(t.code(display_value(1e30f, 1.0f)), 255u);
  // And given them directly.
  EXPECT_EQ(t.code(std::numeric_limits<float>::quiet_NaN()), 0u);
  EXPECT_EQ(t.code(-0.5f), 0u);
  EXPECT_EQ(t.code(1.5f), 255u);
  EXPECT_EQ(t.code(std::numeric_limits<float>::infinity()), 255u);
}

}  // namespace
}  // namespace wt
