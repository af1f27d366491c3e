// Blending two warps: on one surface, weights by confidence and closeness in time; on
// different surfaces the nearer wins; the slope term keeps a slanted surface one
// surface; holes where neither warp has a sample.
#include "engine/warp/blend.hpp"
#include "tests/warp/synthetic_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace wt {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

WarpedImage one_pixel(const V3f& color, float depth, float slope, float confidence,
                      std::uint32_t id) {
  WarpedImage w;
  w.camera = testing::look(V3d(0, 0, 0), V3d(0, 0, 1), 1, 1);
  w.color = Plane<V3f>(1, 1, color);
  w.depth = Plane<float>(1, 1, depth);
  w.depth_slope = Plane<float>(1, 1, slope);
  w.id = Plane<std::uint32_t>(1, 1, id);
  w.material = Plane<std::uint8_t>(1, 1, static_cast<std::uint8_t>(id));
  w.normal = Plane<V3f>(1, 1, V3f(0, 0, -1));
  w.confidence = Plane<float>(1, 1, confidence);
  w.covered = Plane<std::uint8_t>(1, 1, confidence > 0 ? 1 : 0);
  w.covered_count = confidence > 0 ? 1 : 0;
  return w;
}

struct Result {
  Frame frame;
  bool hole;
};

Result run(const WarpedImage& a, const WarpedImage& b, double t) {
  Frame f(0, a.camera);
  const Plane<std::uint8_t> hole = blend(a, b, t, f);
  return {f, hole[0] != 0};
}

TEST(Blend, OneSurfaceIsWeightedByConfidenceAndTime) {
  const WarpedImage a = one_pixel(V3f(1, 0, 0), 5.0f, 0, 1.0f, 3);
  const WarpedImage b = one_pixel(V3f(0, 1, 0), 5.02f, 0, 0.5f, 3);
  const Result r = run(a, b, 0.25);  // a is nearer in time: 0.75 against 0.25
  const float ka = 0.75f / (0.75f + 0.125f);
  EXPECT_FALSE(r.hole);
  EXPECT_NEAR(r.frame.color[0].x, ka, 1e-6);
  EXPECT_NEAR(r.frame.color[0].y, 1 - ka, 1e-6);
  EXPECT_EQ(r.frame.depth[0], 5.0f);  // the G-buffer of the heavier sample
  EXPECT_EQ(r.frame.id[0], 3u);
  // At a keyframe's own time, its sample alone.
  EXPECT_EQ(run(a, b, 0.0).frame.color[0], V3f(1, 0, 0));
  EXPECT_EQ(run(a, b, 1.0).frame.color[0], V3f(0, 1, 0));
}

TEST(Blend, TheNearerSurfaceWinsWhateverTheWeights) {
  const WarpedImage near = one_pixel(V3f(1, 0, 0), 4.0f, 0, 0.2f, 1);
  const WarpedImage far = one_pixel(V3f(0, 1, 0), 5.0f, 0, 1.0f, 2);
  for (double t : {0.0, 0.5, 1.0}) {
    EXPECT_EQ(run(near, far, t).frame.id[0], 1u);
    EXPECT_EQ(run(far, near, t).frame.id[0], 1u);
    EXPECT_EQ(run(far, near, t).frame.color[0], V3f(1, 0, 0));
  }
}

TEST(Blend, TheSlopeTermKeepsASlantedSurfaceOneSurface) {
  // 3 % apart: beyond the relative 1 %, within a quarter pixel of a surface whose depth
  // changes by 0.8 per pixel.
  const WarpedImage a = one_pixel(V3f(1, 0, 0), 6.0f, 0.8f, 1.0f, 1),
                    b = one_pixel(V3f(0, 1, 0), 6.18f, 0.8f, 1.0f, 1);
  EXPECT_NEAR(run(a, b, 0.5).frame.color[0].y, 0.5f, 1e-6);
  const WarpedImage c = one_pixel(V3f(1, 0, 0), 6.0f, 0, 1.0f, 1),
                    d = one_pixel(V3f(0, 1, 0), 6.18f, 0, 1.0f, 1);
  EXPECT_EQ(run(c, d, 0.5).frame.color[0], V3f(1, 0, 0));
}

TEST(Blend, BackgroundBlendsWithBackgroundAndLosesToAnySurface) {
  const WarpedImage sky_a = one_pixel(V3f(0.2f, 0, 0), kInf, 0, 1.0f, 0);
  const WarpedImage sky_b = one_pixel(V3f(0, 0.2f, 0), kInf, 0, 1.0f, 0);
  const Result r = run(sky_a, sky_b, 0.5);
  EXPECT_NEAR(r.frame.color[0].x, 0.1f, 1e-6);
  EXPECT_TRUE(std::isinf(r.frame.depth[0]));
  const WarpedImage far_wall = one_pixel(V3f(0, 0, 1), 1e6f, 0, 0.1f, 9);
  EXPECT_EQ(run(sky_a, far_wall, 0.0).frame.id[0], 9u);
}

TEST(Blend, HolesWhereNeitherWarpHasASample) {
  const WarpedImage none = one_pixel(V3f(0.3f, 0.3f, 0.3f), kInf, 0, 0.0f, 0);
  const WarpedImage some = one_pixel(V3f(1, 1, 1), 3.0f, 0, 0.25f, 4);
  const Result both_empty = run(none, none, 0.5);
  EXPECT_TRUE(both_empty.hole);
  EXPECT_EQ(both_empty.frame.color[0], V3f(0, 0, 0));
  EXPECT_TRUE(std::isinf(both_empty.frame.depth[0]));
  EXPECT_EQ(both_empty.frame.id[0], 0u);
  const Result one = run(none, some, 0.0);  // even at a's time: a has nothing
  EXPECT_FALSE(one.hole);
  EXPECT_EQ(one.frame.color[0], V3f(1, 1, 1));
  EXPECT_EQ(one.frame.id[0], 4u);
}

TEST(Blend, RefusesWarpsOfDifferentSizes) {
  WarpedImage a = one_pixel(V3f(1, 0, 0), 5.0f, 0, 1.0f, 1);
  WarpedImage b = a;
  b.color = Plane<V3f>(2, 1);
  Frame f(0, a.camera);
  EXPECT_THROW(blend(a, b, 0.5, f), std::invalid_argument);
}

}  // namespace
}  // namespace wt
