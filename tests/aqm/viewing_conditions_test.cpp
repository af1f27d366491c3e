#include "engine/aqm/viewing_conditions.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/util/error.hpp"

namespace wt {
namespace {

TEST(ViewingConditions, DefaultsArePrinted) {
  EXPECT_EQ(describe(ViewingConditions{}),
            "ppd 30, fps 30, peak 100 cd/m^2, black 0.1 cd/m^2, ambient 100 lux, "
            "exposure 1, tracking pursuit");
}

TEST(ViewingConditions, TrackingNamesRoundTrip) {
  for (Tracking t : {Tracking::Pursuit, Tracking::None, Tracking::Conservative})
    EXPECT_EQ(parse_tracking(to_string(t)), t);
  try {
    parse_tracking("smooth");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pursuit, none, conservative"),
              std::string::npos);
  }
}

TEST(ViewingConditions, RefusesMeaninglessNumbers) {
  EXPECT_NO_THROW(validate(ViewingConditions{}));
  ViewingConditions v;
  v.ppd = 0;
  EXPECT_THROW(validate(v), Error);
  v = {};
  v.fps = std::nan("");
  EXPECT_THROW(validate(v), Error);
  v = {};
  v.peak_luminance = -5;
  EXPECT_THROW(validate(v), Error);
  v = {};
  v.exposure = 0;
  EXPECT_NO_THROW(validate(v));
  v.exposure = INFINITY;
  EXPECT_THROW(validate(v), Error);
  v = {};
  v.black_level = 0;
  v.ambient_lux = 0;
  EXPECT_NO_THROW(validate(v));
  v.black_level = -0.1;
  EXPECT_THROW(validate(v), Error);
  v = {};
  v.black_level = 100;  // the peak: no contrast left
  EXPECT_THROW(validate(v), Error);
  v = {};
  v.ambient_lux = std::nan("");
  EXPECT_THROW(validate(v), Error);
}

}  // namespace
}  // namespace wt
