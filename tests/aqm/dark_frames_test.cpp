// The metric over black: a real display is never black (black level + reflected room
// light), contrast is measured at a fixed adapting level rather than against the frame's
// own near-zero mean, and no filter rings across the frame. Before, a one-pixel move of a
// small lit object on black lit up 1.7 % of the frame with full-width and full-height
// streaks, and two black frames one code value apart were visible everywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/aqm/spatio_velocity_csf.hpp"
#include "engine/frame/display.hpp"
#include "tests/aqm/test_images.hpp"

namespace wt {
namespace {

constexpr int kWidth = 240, kHeight = 180;

// A lit, textured object (~5 % of the frame, sharp silhouette) on black, its left edge at
// x0: a car model in a dark studio.
Plane<V3f> lit_object(int x0) {
  Plane<V3f> p(kWidth, kHeight, V3f(0, 0, 0));
  const int w = 52, h = 40, y0 = 70;
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      const int u = x - x0, v = y - y0;
      const float shade = 0.25f + 0.5f * static_cast<float>(u) / w +
                          0.2f * test::hash01(u / 3, v / 3, 5);
      p(x, y) = V3f(shade, 0.8f * shade, 0.6f * shade);
    }
  return p;
}

// Euclidean distance in pixels to the nearest differing pixel, brute force
// over the (few) differing pixels.
std::vector<double> distance_to_change(const Plane<V3f>& a, const Plane<V3f>& b) {
  std::vector<std::pair<int, int>> changed;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a(x, y).x != b(x, y).x || a(x, y).y != b(x, y).y || a(x, y).z != b(x, y).z)
        changed.emplace_back(x, y);
  std::vector<double> d(a.size(), 1e18);
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (const auto& [cx, cy] : changed)
        d[static_cast<std::size_t>(y) * a.width() + x] =
            std::min(d[static_cast<std::size_t>(y) * a.width() + x],
                     std::hypot(static_cast<double>(x - cx), static_cast<double>(y - cy)));
  return d;
}

TEST(DarkFrames, AnObjectMovedOnePixelOnBlackIsSeenOnlyNearWhereItChanged) {
  const ViewingConditions viewing;  // 30 ppd: one degree is 30 pixels
  const Plane<V3f> before = lit_object(90), after = lit_object(91);
  AnimationQualityMetric metric(kWidth, kHeight, viewing);
  const AqmResult r = metric.compare(before, after, V2f(0, 0));
  // The move itself is seen (not a metric that sees nothing)...
  EXPECT_GT(r.max_probability, 0.5);
  // ...but nowhere farther than one degree from a pixel that changed: no halo over the
  // black, no streak along the rows and columns of the object's edges.
  const std::vector<double> d = distance_to_change(before, after);
  double farthest = 0, worst_far = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (r.probability[i] > 0.5) farthest = std::max(farthest, d[i]);
    if (d[i] > 2 * viewing.ppd)
      worst_far = std::max(worst_far, static_cast<double>(r.probability[i]));
  }
  EXPECT_LE(farthest, viewing.ppd) << "a pixel above P = 0.5 lies " << farthest
                                   << " px from any change";
  // Two degrees away, practically nothing (the streaks reached P ~ 0.3 across the frame).
  EXPECT_LT(worst_far, 0.02);
  EXPECT_LT(r.share_above_1jnd, 0.01);
}

TEST(DarkFrames, BlackFramesOneCodeValueApartAreBelowOneJnd) {
  const float code1 = srgb_decode(1.0f / 255.0f);
  const Plane<V3f> black = test::grey(96, 64, 0.0f), one = test::grey(96, 64, code1);
  ViewingConditions viewing;  // the default display: 0.1 cd/m^2 black, 100 lux room
  AnimationQualityMetric metric(96, 64, viewing);
  const AqmResult r = metric.compare(black, one, V2f(0, 0));
  EXPECT_LT(r.max_probability, 0.75);
  // A step a viewer does see in a dim room, code 0 against 8 (x1.6 in luminance), is.
  const float code8 = srgb_decode(8.0f / 255.0f);
  EXPECT_GT(metric.compare(black, test::grey(96, 64, code8), V2f(0, 0)).max_probability,
            0.95);
  // On a perfectly black screen in a black room code 1 is an infinite contrast: the
  // floor is what makes the difference.
  viewing.black_level = 0;
  viewing.ambient_lux = 0;
  AnimationQualityMetric perfect(96, 64, viewing);
  EXPECT_GT(perfect.compare(black, one, V2f(0, 0)).max_probability, 0.95);
}

// The same small difference is less visible on a dim frame than on a bright one (the
// eye's sensitivity falls in the dark); with the frame's own mean as the contrast unit
// both read alike.
TEST(DarkFrames, TheSameContrastIsLessVisibleOnADimFrame) {
  // 1.3 times the threshold 1 / CSF at 5 cpd, where the calibration holds (50 cd/m^2).
  const double contrast = 1.3 / csf_for_image_velocity(5.0, 0.0, Tracking::Pursuit);
  auto visible = [contrast](float level) {
    const Plane<V3f> base = test::grey(128, 128, level);
    const Plane<V3f> test = test::with_grating(base, 5.0 / 30.0, contrast);
    AnimationQualityMetric metric(128, 128, ViewingConditions{});
    return metric.compare(base, test, V2f(0, 0)).max_probability;
  };
  const double bright = visible(0.5f), dim = visible(0.02f);
  EXPECT_GT(bright, 0.75);
  EXPECT_LT(bright, 0.99);
  EXPECT_LT(dim, 0.5 * bright);
}

}  // namespace
}  // namespace wt
