// The occlusion-compatible order: where the epipole lands and which way w points, that
// the sheets visit every source pixel exactly once, and that the order is real: with 1x1
// splats and no depth test it gives the z-buffer's answer, reversed it does not.
#include "engine/warp/warp_order.hpp"
#include "engine/warp/forward_warp.hpp"
#include "tests/warp/synthetic_scene.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

namespace wt {
namespace {

using testing::look;

void expect_visits_every_pixel_once(const Epipole& ep, int w, int h, WarpOrder order) {
  std::vector<int> seen(static_cast<std::size_t>(w * h), 0);
  for_each_in_order(traversal(ep, w, h, order), [&](int x, int y) {
    ASSERT_TRUE(x >= 0 && x < w && y >= 0 && y < h);
    ++seen[static_cast<std::size_t>(y * w + x)];
  });
  for (int c : seen) ASSERT_EQ(c, 1);
}

TEST(Epipole, ForwardMotionPutsItInsideTheImageWithPositiveW) {
  const Camera a = look(V3d(0, 0, 0), V3d(0, 0, 1), 160, 120);
  const Camera b = look(V3d(0.1, 0.05, 1.0), V3d(0.1, 0.05, 2), 160, 120);
  const Epipole ep = epipole(a, b);
  EXPECT_FALSE(ep.at_infinity);
  EXPECT_FALSE(ep.coincident);
  EXPECT_GT(ep.w, 0);
  EXPECT_NEAR(ep.x, 80 + a.focal * 0.1, 1e-9);
  EXPECT_NEAR(ep.y, 60 + a.focal * 0.05, 1e-9);
}

TEST(Epipole, BackwardMotionGivesNegativeW) {
  const Camera a = look(V3d(0, 0, 0), V3d(0, 0, 1), 160, 120);
  const Camera b = look(V3d(-0.1, 0, -1.0), V3d(-0.1, 0, 1), 160, 120);
  const Epipole ep = epipole(a, b);
  EXPECT_LT(ep.w, 0);
  EXPECT_NEAR(ep.x, 80 + a.focal * 0.1, 1e-9);  // (-0.1) / (-1)
  EXPECT_NEAR(ep.y, 60, 1e-9);
}

TEST(Epipole, SidewaysMotionPutsItAtInfinityAlongTheMotion) {
  const Camera a = look(V3d(0, 0, 0), V3d(0, 0, 1), 160, 120);
  const Epipole ep = epipole(a, look(V3d(-0.5, 0.5, 0), V3d(-0.5, 0.5, 1), 160, 120));
  EXPECT_TRUE(ep.at_infinity);
  EXPECT_NEAR(ep.direction.x, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(ep.direction.y, std::sqrt(0.5), 1e-12);
}

TEST(Epipole, PureRotationHasCoincidentCentres) {
  const Camera a = look(V3d(1, 2, 3), V3d(1, 2, 4), 160, 120);
  EXPECT_TRUE(epipole(a, look(V3d(1, 2, 3), V3d(3, 1, 4), 160, 120)).coincident);
  EXPECT_TRUE(epipole(a, a).coincident);
}

TEST(Traversal, VisitsEverySourcePixelExactlyOnce) {
  for (const auto& [w, h] :
       {std::pair{16, 12}, std::pair{17, 9}, std::pair{1, 1}, std::pair{5, 1}})
    for (double ex : {-30.0, 0.0, 0.5, 3.2, 8.0, 8.5, 16.0, 17.0, 50.0})
      for (double ey : {-5.0, 0.0, 4.7, 12.0, 40.0})
        for (double ew : {1.0, -1.0})
          for (WarpOrder order :
               {WarpOrder::OcclusionCompatible, WarpOrder::Reversed, WarpOrder::Raster}) {
            Epipole ep;
            ep.x = ex;
            ep.y = ey;
            ep.w = ew;
            expect_visits_every_pixel_once(ep, w, h, order);
          }
  for (double dx : {-1.0, 0.0, 1.0})
    for (double dy : {-1.0, 0.0, 1.0}) {
      Epipole ep;
      ep.at_infinity = true;
      ep.direction = V2d(dx, dy);
      expect_visits_every_pixel_once(ep, 13, 7, WarpOrder::OcclusionCompatible);
      expect_visits_every_pixel_once(ep, 13, 7, WarpOrder::Reversed);
    }
  Epipole same;
  same.coincident = true;
  expect_visits_every_pixel_once(same, 13, 7, WarpOrder::OcclusionCompatible);
}

TEST(Traversal, SplitsIntoFourSheetsTowardAnEpipoleInside) {
  Epipole ep;
  ep.x = 6.2;  // pixels 0..5 lie left of it
  ep.y = 3.0;
  ep.w = 1;
  const Traversal t = traversal(ep, 10, 8, WarpOrder::OcclusionCompatible);
  ASSERT_EQ(t.count, 4);
  const Sheet& top_left = t.sheets[0];
  EXPECT_EQ(top_left.x_begin, 0);
  EXPECT_EQ(top_left.x_end, 6);
  EXPECT_EQ(top_left.x_step, 1);
  EXPECT_EQ(top_left.y_begin, 0);
  EXPECT_EQ(top_left.y_end, 3);
  const Sheet& bottom_right = t.sheets[3];
  EXPECT_EQ(bottom_right.x_begin, 9);
  EXPECT_EQ(bottom_right.x_end, 5);
  EXPECT_EQ(bottom_right.x_step, -1);
  EXPECT_EQ(bottom_right.y_begin, 7);
  EXPECT_EQ(bottom_right.y_end, 2);
  // w < 0: from the epipole outward.
  ep.w = -1;
  const Traversal out = traversal(ep, 10, 8, WarpOrder::OcclusionCompatible);
  EXPECT_EQ(out.sheets[0].x_begin, 5);
  EXPECT_EQ(out.sheets[0].x_step, -1);
  EXPECT_EQ(out.sheets[0].y_begin, 2);
  EXPECT_EQ(out.sheets[0].y_step, -1);
}

// The order alone (1x1 splats, later writes win) against the z-buffer's answer.
struct OrderOutcome {
  int compared = 0;
  int order_wrong = 0;     // the implemented order differs from the z-buffer
  int reversed_wrong = 0;  // the reversed order differs from the z-buffer
};

OrderOutcome compare_orders(const Camera& from, const Camera& to) {
  const testing::SyntheticScene scene = testing::overlapping_boards();
  const Frame key = scene.render(from);
  WarpOptions zbuffer;
  zbuffer.splat = SplatSize::Fixed;
  zbuffer.fixed_splat = 1;
  WarpOptions ordered = zbuffer;
  ordered.depth_test = false;
  WarpOptions reversed = ordered;
  reversed.order = WarpOrder::Reversed;
  const WarpedImage z = warp(key, to, zbuffer), o = warp(key, to, ordered),
                    r = warp(key, to, reversed);
  OrderOutcome out;
  for (std::size_t i = 0; i < z.id.size(); ++i) {
    EXPECT_EQ(z.covered[i], o.covered[i]);
    if (!z.covered[i]) continue;
    ++out.compared;
    out.order_wrong += z.id[i] != o.id[i];
    out.reversed_wrong += z.id[i] != r.id[i];
  }
  std::printf(
      "  %d covered pixels: %d differ from the z-buffer in the implemented order, %d "
      "reversed\n",
      out.compared, out.order_wrong, out.reversed_wrong);
  return out;
}

const Camera kFrom = look(V3d(0, 0, 0), V3d(0, 0.05, 1), 160, 120);

TEST(WarpOrderIsReal, SidewaysMotionWithTheEpipoleAtInfinity) {
  const Camera to = look(V3d(0.35, 0, 0), V3d(0.35, 0.05, 1), 160, 120);
  ASSERT_TRUE(epipole(kFrom, to).at_infinity);
  const OrderOutcome o = compare_orders(kFrom, to);
  EXPECT_EQ(o.order_wrong, 0);
  EXPECT_GT(o.reversed_wrong, o.compared / 200)
      << "the reversed order must show occluded surfaces";
}

TEST(WarpOrderIsReal, ForwardMotionWithTheEpipoleInsideTheImage) {
  const Camera to = look(V3d(0.15, -0.1, 1.2), V3d(0.15, -0.05, 2.2), 160, 120);
  const Epipole ep = epipole(kFrom, to);
  ASSERT_GT(ep.w, 0);
  ASSERT_TRUE(ep.x > 0 && ep.x < 160 && ep.y > 0 && ep.y < 120);
  const OrderOutcome o = compare_orders(kFrom, to);
  EXPECT_EQ(o.order_wrong, 0);
  EXPECT_GT(o.reversed_wrong, o.compared / 200);
}

TEST(WarpOrderIsReal, BackwardMotionWithTheEpipoleInsideTheImage) {
  const Camera to = look(V3d(-0.1, 0.1, -1.0), V3d(-0.1, 0.15, 0), 160, 120);
  const Epipole ep = epipole(kFrom, to);
  ASSERT_LT(ep.w, 0);
  ASSERT_TRUE(ep.x > 0 && ep.x < 160 && ep.y > 0 && ep.y < 120);
  const OrderOutcome o = compare_orders(kFrom, to);
  EXPECT_EQ(o.order_wrong, 0);
  EXPECT_GT(o.reversed_wrong, o.compared / 200);
}

TEST(WarpOrderIsReal, GeneralMotionWithTheEpipoleOutsideTheImage) {
  const Camera to = look(V3d(0.6, -0.3, 0.4), V3d(0.2, -0.2, 1.4), 160, 120);
  const OrderOutcome o = compare_orders(kFrom, to);
  EXPECT_EQ(o.order_wrong, 0);
  EXPECT_GT(o.reversed_wrong, o.compared / 200);
}

}  // namespace
}  // namespace wt
