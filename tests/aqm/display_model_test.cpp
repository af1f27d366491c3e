#include "engine/aqm/display_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/aqm/amplitude_nonlinearity.hpp"
#include "engine/aqm/global_contrast.hpp"
#include "engine/util/error.hpp"

namespace wt {
namespace {

TEST(DisplayModel, ClampsExposedValuesPerChannel) {
  EXPECT_EQ(display_value(0.5f, 1.0f), 0.5f);
  EXPECT_EQ(display_value(0.5f, 4.0f), 1.0f);
  EXPECT_EQ(display_value(-0.2f, 1.0f), 0.0f);
  EXPECT_NEAR(displayed_luminance(V3f(1, 1, 1), 1, 100), 100.0f, 1e-4);
  EXPECT_NEAR(displayed_luminance(V3f(2, 0, 0), 1, 100), 21.26f,
              1e-4);  // red clamps alone
  EXPECT_NEAR(displayed_luminance(V3f(0, 0.5f, 0), 2, 80), 0.7152f * 80, 1e-4);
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

TEST(GlobalContrast, IsSymmetricAndFlooredAtTheBlackLevel) {
  const GlobalContrast a = global_contrast(100.0, 300.0, 10);
  const GlobalContrast b = global_contrast(300.0, 100.0, 10);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_DOUBLE_EQ(a.mean_response, 20.0);
  EXPECT_DOUBLE_EQ(a.scale, kCalibrationGain / (20.0 * nonlinearity_log_slope(20.0)));
  const GlobalContrast black = global_contrast(0.0, 0.0, 10);
  EXPECT_GT(black.mean_response, 0.0);
  EXPECT_TRUE(std::isfinite(black.scale));
}

}  // namespace
}  // namespace wt
