// The metric's detection thresholds for drifting Gabors against 1/CSF: after the one
// calibration (global_contrast.hpp) at the calibration stimulus exactly, within 0.15
// log10 at the band peaks and velocities of the cases below (TARGETS.md); between bands
// within the cortex transform's expected rise. Not everywhere: engine/aqm/README.md lists
// the cases that miss, and KnownMissesStillMissAsTheReadmeSays keeps that list true (it
// fails when one of them is fixed, so that the README and this list are updated).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/aqm/gabor_threshold.hpp"
#include "engine/aqm/spatio_velocity_csf.hpp"

namespace wt {
namespace {

GaborStimulus gabor(double f, double v) {
  GaborStimulus s;
  s.frequency_cpd = f;
  s.sigma_deg = std::max(1.0, 2.0 / f);
  s.velocity_deg_s = v;
  return s;
}

double log_error(double f, double v, Tracking tracking) {
  ViewingConditions viewing;
  viewing.tracking = tracking;
  const ThresholdMeasurement m = detection_threshold(gabor(f, v), viewing);
  EXPECT_TRUE(m.detectable) << f << " cpd " << v << " deg/s";
  return std::log10(m.contrast * csf_for_image_velocity(f, v, tracking));
}

TEST(Calibration, TheCalibrationStimulusIsDetectedWith75PercentAtOneOverCsf) {
  ViewingConditions viewing;
  const GaborStimulus s = gabor(5, 0);
  const double contrast = 1.0 / csf_for_image_velocity(5, 0, viewing.tracking);
  const int size = gabor_image_size(s, viewing.ppd);
  AnimationQualityMetric metric(size, size, viewing);
  const AqmResult r =
      metric.compare(uniform_image(s.background, size),
                     gabor_image(s, contrast, viewing.ppd, size), V2f(0, 0));
  EXPECT_NEAR(r.max_probability, 0.75, 0.002);
}

TEST(Calibration, ThresholdsAtTheBandPeaksFollowOneOverCsf) {
  // 1.25..10 cpd at 30 ppd; band 1's peak (20 cpd = 0.667 c/p) lies beyond Nyquist.
  struct Case {
    double f, v;
    Tracking tracking;
  };
  const Case cases[] = {{1.25, 0, Tracking::Pursuit}, {1.25, 8, Tracking::None},
                        {1.25, 8, Tracking::Pursuit}, {2.5, 0, Tracking::Pursuit},
                        {2.5, 4, Tracking::None},     {2.5, 8, Tracking::Pursuit},
                        {5, 2, Tracking::None},       {5, 4, Tracking::None},
                        {5, 8, Tracking::Pursuit},    {10, 0, Tracking::Pursuit},
                        {10, 1, Tracking::None},      {10, 8, Tracking::Pursuit},
                        // 1/CSF = 0.48: the base band's adaptation pool keeps the
                        // non-linearity's distortion product out (it read -0.30)
                        {10, 2, Tracking::None}};
  for (const Case& c : cases) {
    const double e = log_error(c.f, c.v, c.tracking);
    std::printf("  %5.2f cpd %2.0f deg/s %-8s threshold x CSF: %+.3f log10\n", c.f, c.v,
                to_string(c.tracking), e);
    EXPECT_LT(std::abs(e), 0.15)
        << c.f << " cpd " << c.v << " deg/s " << to_string(c.tracking);
  }
}

TEST(Calibration, ThresholdsBetweenBandsFollowOneOverCsfAtRest) {
  // A grating between two band peaks splits over both; the channel weights' 3.5-th
  // powers add up to 1, so the split loses nothing (with plain shares it rose by up to
  // 0.26 log10). Each half is read at its band's centre frequency, which is what is left
  // where the CSF is steep (KnownMisses).
  for (double f : {1.25 * std::sqrt(2.0), 2.5 * std::sqrt(2.0), 5 * std::sqrt(2.0)}) {
    const double e = log_error(f, 0, Tracking::Pursuit);
    std::printf("  %5.2f cpd static threshold x CSF: %+.3f log10\n", f, e);
    EXPECT_LT(std::abs(e), 0.1) << f << " cpd";
  }
}

// The Gabor's orientation must not matter at a band peak: 15 and 45 deg fall between two
// fans (shares 0.5 / 0.5), 0 and 30 deg on a fan's centre. Before the power-complementary
// weights the oblique ones read 0.21 log10 less visible.
TEST(Calibration, ThresholdsAtTheBandPeaksDoNotDependOnOrientation) {
  for (double f : {2.5, 5.0, 10.0})
    for (double v : {0.0, 4.0}) {
      double low = 1e9, high = -1e9;
      for (double orientation : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0}) {
        ViewingConditions viewing;
        GaborStimulus s = gabor(f, v);
        s.orientation_deg = orientation;
        const ThresholdMeasurement m = detection_threshold(s, viewing);
        ASSERT_TRUE(m.detectable);
        const double e =
            std::log10(m.contrast * csf_for_image_velocity(f, v, viewing.tracking));
        EXPECT_LT(std::abs(e), 0.15) << f << " cpd " << v << " deg/s " << orientation;
        low = std::min(low, e);
        high = std::max(high, e);
      }
      std::printf("  %5.2f cpd %2.0f deg/s: orientations 0..90 within %.3f log10\n", f, v,
                  high - low);
      EXPECT_LT(high - low, 0.03) << f << " cpd " << v << " deg/s";
    }
}

TEST(Calibration, KnownMissesStillMissAsTheReadmeSays) {
  struct Miss {
    double f, v;
    double documented;  // engine/aqm/README.md, "Accuracy"
  };
  // Between bands with motion where the CSF falls steeply: each half of the split is read
  // at its band's centre frequency, the lower one more sensitive than the stimulus.
  for (const Miss& m : {Miss{5 * std::sqrt(2.0), 2, -0.55}, Miss{10 * std::sqrt(2.0), 1, -0.88},
                        Miss{10 * std::sqrt(2.0), 0, -0.41}}) {
    const double e = log_error(m.f, m.v, m.v > 0 ? Tracking::None : Tracking::Pursuit);
    std::printf("  %5.2f cpd %2.0f deg/s %s: %+.3f log10 (README: %+.2f)\n", m.f, m.v,
                m.v > 0 ? "none" : "pursuit", e,
                m.documented);
    EXPECT_LT(e, -0.15) << m.f << " cpd: no longer a miss; update engine/aqm/README.md";
    EXPECT_NEAR(e, m.documented, 0.05) << m.f << " cpd: the README's figure is stale";
  }
}

}  // namespace
}  // namespace wt
