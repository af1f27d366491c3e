// The warp equation in the relative form agrees with projecting the unprojected point,
// keeps q.z = z2 / z1, moves the background by the rotation alone, and stays exact when
// the cameras sit 10 km from the origin.
#include "engine/warp/warp_equation.hpp"
#include "tests/warp/synthetic_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace wt {
namespace {

using testing::look;

void expect_matches_projection(const Camera& a, const Camera& b, double tolerance_px) {
  const WarpEquation eq = warp_equation(a, b);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uu(0, a.width), vv(0, a.height), zz(0.3, 50);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const double u = uu(rng), v = vv(rng), z = zz(rng);
    const V3d p = a.unproject(u, v, z);
    double z2 = 0;
    const V2d expected = b.project(p, &z2);
    double q[3];
    eq.apply(u, v, 1.0 / z, q);
    EXPECT_NEAR(q[2], z2 / z, 1e-9 * std::max(1.0, std::abs(z2 / z)));
    if (z2 <= 0) continue;
    worst = std::max(
        {worst, std::abs(q[0] / q[2] - expected.x), std::abs(q[1] / q[2] - expected.y)});
  }
  EXPECT_LT(worst, tolerance_px);
}

TEST(WarpEquation, AgreesWithProjectingTheUnprojectedPoint) {
  const Camera a = look(V3d(0.3, -0.2, 0.1), V3d(1, 0.4, 8), 160, 120);
  const Camera b = look(V3d(0.9, 0.1, 1.4), V3d(-2, 0.2, 9), 200, 100, 45);
  expect_matches_projection(a, b, 1e-7);
}

TEST(WarpEquation, IdenticalCamerasGiveTheIdentity) {
  const Camera a = look(V3d(2, 3, 4), V3d(5, 1, 9), 64, 48);
  const WarpEquation eq = warp_equation(a, a);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(eq.e[i], 0.0);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(eq.h[i][j], i == j ? 1.0 : 0.0, 1e-12);
  }
}

TEST(WarpEquation, BackgroundMovesByTheRotationAlone) {
  // delta = 0: the direction through (u, v) seen from the other camera, whatever the
  // eyes' distance.
  const Camera a = look(V3d(0, 0, 0), V3d(0.2, 0.1, 1), 160, 120);
  const Camera b = look(V3d(30, -4, 12), V3d(30.5, -3.8, 13), 160, 120);
  const WarpEquation eq = warp_equation(a, b);
  for (double u : {3.5, 80.0, 150.25})
    for (double v : {1.5, 60.0, 119.0}) {
      const V3d dir = a.ray_direction(u, v);
      const V2d expected = b.project(b.eye + dir);
      double q[3];
      eq.apply(u, v, 0.0, q);
      EXPECT_NEAR(q[0] / q[2], expected.x, 1e-9);
      EXPECT_NEAR(q[1] / q[2], expected.y, 1e-9);
    }
}

TEST(WarpEquation, StaysExactTenKilometresFromTheOrigin) {
  const V3d far(1e4, 2e3, -9.8e3);
  const Camera a = look(far + V3d(0.3, -0.2, 0.1), far + V3d(1, 0.4, 8), 160, 120);
  const Camera b = look(far + V3d(0.9, 0.1, 1.4), far + V3d(-2, 0.2, 9), 160, 120);
  // The reference (project(unproject)) is itself in double: both agree far below 1e-3 px.
  expect_matches_projection(a, b, 1e-5);
}

TEST(WarpEquation, DisparityOfBackgroundAndInvalidDepthsIsZero) {
  EXPECT_EQ(disparity(std::numeric_limits<float>::infinity()), 0.0);
  EXPECT_EQ(disparity(std::numeric_limits<float>::quiet_NaN()), 0.0);
  EXPECT_EQ(disparity(0.0f), 0.0);
  EXPECT_EQ(disparity(-1.0f), 0.0);
  EXPECT_DOUBLE_EQ(disparity(4.0f), 0.25);
}

}  // namespace
}  // namespace wt
