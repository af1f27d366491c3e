#include "engine/aqm/probability_summation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/util/error.hpp"

namespace wt {
namespace {

TEST(ProbabilitySummation, OneJndIs75PercentTwoAre9375) {
  EXPECT_NEAR(jnd(0.75), 1.0, 1e-12);
  EXPECT_NEAR(jnd(0.9375), 2.0, 1e-12);
  EXPECT_EQ(jnd(0.0), 0.0);
  EXPECT_TRUE(std::isinf(jnd(1.0)));
  EXPECT_NEAR(probability_of_jnd(1), 0.75, 1e-12);
  EXPECT_NEAR(probability_of_jnd(2), 0.9375, 1e-12);
}

TEST(ProbabilitySummation, PsychometricFunctionGives63PercentAtThreshold) {
  EXPECT_NEAR(psychometric_probability(1.0, 1.0), 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(psychometric_probability(-2.0, 2.0), 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_EQ(psychometric_probability(0.0, 1.0), 0.0);
  EXPECT_NEAR(psychometric_term(2.0f), std::pow(2.0, 3.5), 1e-4);
}

TEST(ProbabilitySummation, SummedTermsEqualTheProductOfMisses) {
  const double a = 0.6, b = 1.3;  // |dC| / Te of two channels
  const double product = 1.0 - (1.0 - psychometric_probability(a, 1)) *
                                   (1.0 - psychometric_probability(b, 1));
  EXPECT_NEAR(probability_from_sum(psychometric_term(static_cast<float>(a)) +
                                   psychometric_term(static_cast<float>(b))),
              product, 1e-6);
}

TEST(ProbabilitySummation, ShareAboveCountsOnlyUnmaskedPixels) {
  Plane<float> p(4, 1);
  p[0] = 0.1f, p[1] = 0.75f, p[2] = 0.95f, p[3] = 0.5f;
  EXPECT_DOUBLE_EQ(share_above(p, 0.75), 0.5);
  EXPECT_DOUBLE_EQ(share_above(p, 0.9375), 0.25);
  Plane<std::uint8_t> ignore(4, 1, 0);
  ignore[2] = 1;
  EXPECT_DOUBLE_EQ(share_above(p, 0.75, &ignore), 1.0 / 3.0);
  ignore.fill(1);
  EXPECT_EQ(share_above(p, 0.75, &ignore), 0.0);
  Plane<std::uint8_t> wrong(2, 2, 0);
  EXPECT_THROW(share_above(p, 0.75, &wrong), Error);
}

}  // namespace
}  // namespace wt
