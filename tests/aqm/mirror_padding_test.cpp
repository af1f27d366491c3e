#include "engine/aqm/mirror_padding.hpp"

#include <gtest/gtest.h>

namespace wt {
namespace {

TEST(MirrorPadding, RoundsToSizesOfTwoThreeFiveSeven) {
  EXPECT_EQ(fast_fft_size(1), 1);
  EXPECT_EQ(fast_fft_size(11), 12);
  EXPECT_EQ(fast_fft_size(97), 98);
  EXPECT_EQ(padded_size(640), 672);
  EXPECT_EQ(padded_size(480), 512);
  EXPECT_EQ(padded_size(1), 35);
}

TEST(MirrorPadding, ReflectsAboutPixelEdgesAsOftenAsNeeded) {
  const int m = kMirrorMargin;
  EXPECT_EQ(mirror_index(m, 5), 0);
  EXPECT_EQ(mirror_index(m + 4, 5), 4);
  EXPECT_EQ(mirror_index(m - 1, 5), 0);
  EXPECT_EQ(mirror_index(m - 2, 5), 1);
  EXPECT_EQ(mirror_index(m + 5, 5), 4);
  EXPECT_EQ(mirror_index(m + 6, 5), 3);
  for (int p = 0; p < 40; ++p) {
    EXPECT_EQ(mirror_index(p, 1), 0);
    const int x = mirror_index(p, 3);
    EXPECT_TRUE(x >= 0 && x < 3);
  }
}

}  // namespace
}  // namespace wt
