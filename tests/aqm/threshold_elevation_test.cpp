#include "engine/aqm/threshold_elevation.hpp"

#include <gtest/gtest.h>

namespace wt {
namespace {

TEST(ThresholdElevation, MatchesTheDesignVectors) {
  EXPECT_NEAR(threshold_elevation(0.1, 1.0), 1.031, 5e-4);
  EXPECT_NEAR(threshold_elevation(0.5, 1.0), 3.009, 5e-4);
  EXPECT_NEAR(threshold_elevation(1.0, 1.0), 6.001, 5e-4);
  EXPECT_NEAR(threshold_elevation(10.0, 1.0), 60.0, 0.05);
  EXPECT_NEAR(threshold_elevation(1.0, 0.7), 1.189, 5e-4);
  EXPECT_NEAR(threshold_elevation(10.0, 0.7), 5.014, 5e-4);
  EXPECT_EQ(threshold_elevation(-1.0, 1.0), threshold_elevation(1.0, 1.0));
  EXPECT_EQ(threshold_elevation(0.0, 0.8), 1.0);
}

TEST(ThresholdElevation, SlopesByBand) {
  for (int band : {1, 2, 3}) EXPECT_EQ(masking_slope(band), 1.0);
  for (int band : {4, 5}) EXPECT_EQ(masking_slope(band), 0.8);
  EXPECT_EQ(masking_slope(6), 0.7);
}

TEST(ThresholdElevation, TableFollowsTheFormulaAndNeverReadsBelowOne) {
  for (double slope : {1.0, 0.8, 0.7}) {
    const ThresholdElevationTable table(slope);
    float previous = 0;
    for (double m = 1e-7; m < 1e6; m *= 1.0173) {
      const float read = table(static_cast<float>(m));
      const double exact = threshold_elevation(static_cast<float>(m), slope);
      ASSERT_NEAR(read, exact, 1e-4 * exact) << "m " << m << " s " << slope;
      ASSERT_GE(read, 1.0f);
      ASSERT_GE(read, previous);
      previous = read;
    }
    EXPECT_EQ(table(0.0f), 1.0f);
  }
}

TEST(ThresholdElevation, MutualMaskingTakesTheSmallerElevationAtLeastOne) {
  EXPECT_EQ(mutual_threshold_elevation(3.0f, 2.0f), 2.0f);
  EXPECT_EQ(mutual_threshold_elevation(2.0f, 3.0f), 2.0f);
  EXPECT_EQ(mutual_threshold_elevation(0.5f, 3.0f), 1.0f);
}

}  // namespace
}  // namespace wt
