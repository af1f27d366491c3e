#include "engine/plan/key_spacing.hpp"
#include "engine/util/error.hpp"

#include <gtest/gtest.h>

namespace wt {
namespace {

TEST(KeySpacing, KeyframesEveryNAndTheLastFrame) {
  EXPECT_EQ(KeySpacing(200, 25).keyframes(),
            (std::vector<int>{0, 25, 50, 75, 100, 125, 150, 175, 199}));
  EXPECT_EQ(KeySpacing(51, 25).keyframes(), (std::vector<int>{0, 25, 50}));
  EXPECT_EQ(KeySpacing(1, 25).keyframes(), (std::vector<int>{0}));
  EXPECT_EQ(KeySpacing(5, 1).keyframes(), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(KeySpacing, EveryFrameBelongsToTheSegmentOfItsKeyframes) {
  const KeySpacing s(200, 25);
  for (int f = 0; f < 200; ++f) {
    const Segment seg = s.segment_of(f);
    EXPECT_LE(seg.a, f);
    EXPECT_GE(seg.b, f);
    EXPECT_TRUE(s.is_keyframe(seg.a) && s.is_keyframe(seg.b)) << f;
    for (int k = seg.a + 1; k < seg.b; ++k) EXPECT_FALSE(s.is_keyframe(k));
  }
  EXPECT_EQ(s.segment_of(199).a, 175);
  EXPECT_EQ(s.segment_of(175).b, 199);
  EXPECT_EQ(s.segment_of(25).a, 25);
  EXPECT_EQ(s.segment_of(24).b, 25);
}

TEST(KeySpacing, MiddleAndSplitRule) {
  EXPECT_EQ((Segment{0, 25}).middle(), 12);
  EXPECT_EQ((Segment{175, 199}).middle(), 187);
  EXPECT_TRUE((Segment{0, 3}).splittable());
  EXPECT_FALSE((Segment{0, 2}).splittable());
}

TEST(KeySpacing, RefusesImpossibleArguments) {
  EXPECT_THROW(KeySpacing(0, 25), Error);
  EXPECT_THROW(KeySpacing(10, 0), Error);
}

}  // namespace
}  // namespace wt
