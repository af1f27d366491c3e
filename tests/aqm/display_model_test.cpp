#include "engine/aqm/display_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/aqm/amplitude_nonlinearity.hpp"
#include "engine/aqm/global_contrast.hpp"
#include "engine/util/error.hpp"

namespace wt {
namespace {

TEST(DisplayModel, ClampsExposedValuesPerChannel) {
  EXPECT_EQ(display_value(0.5f, 1.0f), 0.5f);
  EXPECT_EQ(display_value(0.5f, 4.0f), 1.0f);
  EXPECT_EQ(display_value(-0.2f, 1.0f), 0.0f);
  DisplayModel d;
  d.black = 0;
  EXPECT_NEAR(d.luminance(V3f(1, 1, 1)), 100.0f, 1e-4);
  EXPECT_NEAR(d.luminance(V3f(2, 0, 0)), 21.26f, 1e-4);  // red clamps alone
  d.exposure = 2;
  d.peak = 80;
  EXPECT_NEAR(d.luminance(V3f(0, 0.5f, 0)), 0.7152f * 80, 1e-4);
}

TEST(DisplayModel, BlackIsTheBlackLevelPlusTheReflectedRoomLight) {
  ViewingConditions v;
  const DisplayModel d = DisplayModel::of(v);
  // Defaults: 0.1 cd/m^2 black, 100 lux on a screen reflecting 1 %: 0.318 cd/m^2.
  EXPECT_NEAR(d.reflected, 1.0 / std::numbers::pi, 1e-6);
  EXPECT_NEAR(d.luminance(V3f(0, 0, 0)), 0.1 + 1.0 / std::numbers::pi, 1e-5);
  EXPECT_NEAR(d.luminance(V3f(1, 1, 1)), 100.0 + 1.0 / std::numbers::pi, 1e-4);
  // Code 1 of 255 (sRGB) adds 0.03 cd/m^2 to that floor: a 7 % step, not an infinite one.
  const float code1 = srgb_decode(1.0f / 255.0f);
  const double step = d.luminance(V3f(code1, code1, code1)) / d.luminance(V3f(0, 0, 0));
  EXPECT_NEAR(step, 1.073, 0.002);
  v.black_level = 0;
  v.ambient_lux = 0;
  EXPECT_EQ(DisplayModel::of(v).luminance(V3f(0, 0, 0)), 0.0f);
}

TEST(DisplayModel, RefusesNaNAndInfNamingThePixel) {
  Plane<V3f> image(3, 2, V3f(0.5f, 0.5f, 0.5f));
  EXPECT_NO_THROW(require_finite(image, "the test frame"));
  image(2, 1).y = std::numeric_limits<float>::quiet_NaN();
  try {
    require_finite(image, "the test frame");
    FAIL() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the test frame"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("(2, 1)"), std::string::npos) << e.what();
  }
  Plane<V2f> flow(2, 2, V2f(0, 0));
  flow(0, 1).x = std::numeric_limits<float>::infinity();
  EXPECT_THROW(require_finite(flow, "the velocity field"), Error);
}

TEST(AmplitudeNonlinearity, IsDalysCurveGuardedAtZero) {
  EXPECT_EQ(amplitude_nonlinearity(0.0f), 0.0f);
  EXPECT_NEAR(amplitude_nonlinearity(100.0f),
              100.0 * 100.0 / (100.0 + 12.6 * std::pow(100.0, 0.63)), 1e-3);
  EXPECT_GT(amplitude_nonlinearity(1e-30f), 0.0f);
}

TEST(AmplitudeNonlinearity, LogSlopeMatchesTheCurve) {
  for (double l : {0.1, 10.0, 100.0, 1000.0}) {
    const double h = 1e-3;
    const double numeric =
        (std::log(amplitude_nonlinearity(static_cast<float>(l * std::exp(h)))) -
         std::log(amplitude_nonlinearity(static_cast<float>(l * std::exp(-h))))) /
        (2 * h);
    EXPECT_NEAR(nonlinearity_log_slope(amplitude_nonlinearity(static_cast<float>(l))),
                numeric, 2e-3)
        << l;
  }
  EXPECT_NEAR(nonlinearity_log_slope(amplitude_nonlinearity(100.0f)), 0.258, 1e-3);
  EXPECT_NEAR(nonlinearity_log_slope(amplitude_nonlinearity(10.0f)), 0.312, 1e-3);
}

// The contrast unit is the response at one adapting level, whatever the frames' mean: a
// black pair is not divided by its near-zero mean (the false alarms over black frames).
TEST(GlobalContrast, IsMeasuredAtTheAdaptingLevelWhateverTheFramesMean) {
  const GlobalContrast a = global_contrast(100.0, 300.0, 10);
  const GlobalContrast b = global_contrast(300.0, 100.0, 10);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_DOUBLE_EQ(a.mean_response, 20.0);
  const double adapted = amplitude_nonlinearity(static_cast<float>(kAdaptingLuminance));
  EXPECT_DOUBLE_EQ(a.scale,
                   kCalibrationGain / (adapted * nonlinearity_log_slope(adapted)));
  const GlobalContrast black = global_contrast(0.0, 0.0, 10);
  EXPECT_EQ(black.mean_response, 0.0);
  EXPECT_EQ(black.scale, a.scale);
}

}  // namespace
}  // namespace wt
