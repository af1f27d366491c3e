#include "engine/aqm/spatio_velocity_csf.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/aqm/cortex_transform.hpp"

namespace wt {
namespace {

// AQM.md's vectors, with the digits the closed form gives (to check 1e-4 relative) and
// the design's printed values (to check both agree).
struct Vector {
  double rho, r, exact, printed;
};

TEST(SpatioVelocityCsf, MatchesTheDesignVectorsTo1e4Relative) {
  for (const Vector& v :
       {Vector{4, 0.15, 237.2818, 237.28}, Vector{1, 1, 108.1861, 108.19},
        Vector{2, 3, 188.5711, 188.57}, Vector{0.5, 10, 138.6043, 138.60},
        Vector{0.5, 50, 4.184895, 4.18}}) {
    const double csf = spatio_velocity_csf(v.rho, v.r);
    EXPECT_NEAR(csf, v.exact, 1e-4 * v.exact) << "rho " << v.rho << " r " << v.r;
    EXPECT_NEAR(csf, v.printed, 0.005) << "rho " << v.rho << " r " << v.r;
  }
}

TEST(SpatioVelocityCsf, PeaksAt4835CpdWith2454AtTheDrift) {
  const double peak = csf_peak_frequency(0.15);
  EXPECT_NEAR(peak, 4.835, 5e-4);
  EXPECT_NEAR(spatio_velocity_csf(peak, 0.15), 245.4, 0.05);
  EXPECT_GT(spatio_velocity_csf(peak, 0.15), spatio_velocity_csf(peak * 1.01, 0.15));
  EXPECT_GT(spatio_velocity_csf(peak, 0.15), spatio_velocity_csf(peak * 0.99, 0.15));
}

TEST(SpatioVelocityCsf, IsNeverEvaluatedAtZeroVelocity) {
  EXPECT_EQ(spatio_velocity_csf(4, 0), 0.0);
  EXPECT_EQ(spatio_velocity_csf(4, -1), 0.0);
  EXPECT_EQ(spatio_velocity_csf(0, 1), 0.0);
  EXPECT_EQ(drift_floor(0.0), kDriftVelocity);
  EXPECT_EQ(drift_floor(-0.05), kDriftVelocity);
  EXPECT_EQ(drift_floor(-2.0), 2.0);
}

TEST(SpatioVelocityCsf, SmoothPursuitLeavesAFractionOfTheImageVelocity) {
  EXPECT_DOUBLE_EQ(pursuit_retinal_speed(0), -0.15);
  EXPECT_NEAR(pursuit_retinal_speed(10), 10 - 8.35, 1e-12);
  EXPECT_NEAR(pursuit_retinal_speed(200), 120, 1e-12);  // the eye tops out at 80 deg/s
  // Slow motion is fully tracked: only the drift remains.
  EXPECT_EQ(drift_floor(pursuit_retinal_speed(0.5)), 0.15);
}

TEST(SpatioVelocityCsf, ConservativeTrackingKeepsTheLargerSensitivity) {
  for (double rho : {0.5, 2.0, 8.0})
    for (double v : {0.0, 1.0, 5.0, 20.0}) {
      const double p = csf_for_image_velocity(rho, v, Tracking::Pursuit);
      const double n = csf_for_image_velocity(rho, v, Tracking::None);
      EXPECT_EQ(csf_for_image_velocity(rho, v, Tracking::Conservative), std::max(p, n));
    }
  // At low frequency the untracked (faster) retinal image is seen better (paper, 5.2).
  EXPECT_GT(csf_for_image_velocity(0.5, 5, Tracking::None),
            csf_for_image_velocity(0.5, 5, Tracking::Pursuit));
  EXPECT_LT(csf_for_image_velocity(8, 5, Tracking::None),
            csf_for_image_velocity(8, 5, Tracking::Pursuit));
}

TEST(SpatioVelocityCsf, TableFollowsTheClosedForm) {
  for (int band = 1; band <= kBaseBand; ++band) {
    const double rho = band_peak_cycles_per_pixel(band) * 30.0;
    const CsfTable table(rho);
    for (double r = 0.15; r < 500; r *= 1.0137) {
      const double exact = spatio_velocity_csf(rho, r);
      const double read = table(static_cast<float>(r));
      // 1e-4 relative where a display can show the threshold (CSF >= 1), 3e-4 below.
      if (exact >= 1) {
        EXPECT_NEAR(read, exact, 1e-4 * exact) << "rho " << rho << " r " << r;
      } else if (exact > 1e-3) {
        EXPECT_NEAR(read, exact, 3e-4 * exact) << "rho " << rho << " r " << r;
      } else {
        EXPECT_NEAR(read, exact, 1e-6);
      }
    }
  }
}

}  // namespace
}  // namespace wt
