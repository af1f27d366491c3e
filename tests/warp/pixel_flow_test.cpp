// Pixel flow against the analytic projection of each pixel's 3D point (max error 1e-3
// px, also 10 km from the origin), and its validity against analytic visibility: in
// front, inside the image, not occluded; forward and backward motion with the epipole
// inside the image, pure rotation, no motion, background, a grazing floor, odd sizes.
#include "engine/warp/pixel_flow.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/warp_order.hpp"
#include "tests/warp/image_checks.hpp"
#include "tests/warp/synthetic_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace wt {
namespace {

using testing::look;
using testing::SyntheticScene;

struct FlowCheck {
  std::size_t valid = 0, visible = 0, disagree = 0, behind = 0, outside = 0;
  double max_error = 0;
};

// The flow of `from` (its depth plane) into `to`, against project(unproject) in double
// world coordinates; visibility from an analytic ray cast in `scene` (when given).
FlowCheck check_flow(const Camera& from, const Plane<float>& depth, const Camera& to,
                     const PixelFlow& flow, const SyntheticScene* scene = nullptr,
                     const Frame* to_truth = nullptr) {
  FlowCheck c;
  const Plane<std::uint8_t> to_edge =
      to_truth ? testing::near_edges(to_truth->depth, to_truth->id, 1)
               : Plane<std::uint8_t>(to.width, to.height, 0);
  for (int y = 0; y < from.height; ++y)
    for (int x = 0; x < from.width; ++x) {
      const double u = x + 0.5, v = y + 0.5;
      const float z = depth(x, y);
      double z2 = 0;
      V2d p;
      V3d point;
      if (std::isinf(z)) {
        const V3d dir = from.ray_direction(u, v);
        p = to.project(to.eye + dir, &z2);
      } else {
        point = from.unproject(u, v, z);
        p = to.project(point, &z2);
      }
      const bool in_front = z2 > 1e-6 * (std::isinf(z) ? 1.0 : z);
      const bool inside =
          in_front && p.x >= 0 && p.y >= 0 && p.x < to.width && p.y < to.height;
      c.behind += !in_front;
      c.outside += in_front && !inside;
      const bool valid = flow.valid(x, y) != 0;
      c.valid += valid;
      if (!inside) {
        EXPECT_FALSE(valid) << x << " " << y;
        EXPECT_EQ(flow.offset(x, y), V2f(0, 0));
        continue;
      }
      if (valid) {
        c.max_error =
            std::max({c.max_error, std::abs(double(flow.offset(x, y).x) - (p.x - u)),
                      std::abs(double(flow.offset(x, y).y) - (p.y - v))});
      }
      if (!scene) continue;
      // Visible: the first hit from the other eye toward the point is the point.
      bool visible;
      if (std::isinf(z)) {
        visible = !scene->cast(to.eye, from.ray_direction(u, v)).rect;
      } else {
        const testing::Hit h = scene->cast(to.eye, point - to.eye);
        visible = h.rect && h.t > 1.0 - 1e-6;
      }
      c.visible += visible;
      const int px = static_cast<int>(p.x), py = static_cast<int>(p.y);
      // Where the point lands next to an edge of the other frame, its nearest sample may
      // belong to the other side: the discrete test cannot be exact there.
      if (visible != valid && !to_edge(px, py)) {
        if (c.disagree < 5)
          std::printf("  disagree at %d %d: valid %d visible %d\n", x, y, valid, visible);
        ++c.disagree;
      }
    }
  std::printf(
      "  valid %zu, visible %zu, disagree %zu (away from edges), behind %zu, outside "
      "%zu, max error %.3g px\n",
      c.valid, c.visible, c.disagree, c.behind, c.outside, c.max_error);
  return c;
}

const Camera kFrom = look(V3d(0, 0, 0), V3d(0, 0.05, 1), 160, 120);

void expect_exact_flow(const Camera& from, const Camera& to,
                       const SyntheticScene& scene = testing::overlapping_boards()) {
  const Frame key = scene.render(from);
  const Frame other = scene.render(to);
  const PixelFlow visible_only = pixel_flow(from, key.depth, to, &other.depth);
  const FlowCheck c = check_flow(from, key.depth, to, visible_only, &scene, &other);
  EXPECT_LE(c.max_error, 1e-3);
  EXPECT_EQ(c.disagree, 0u);
  EXPECT_GT(c.valid, 0u);
  // Without the other depth: every point in front and inside is valid.
  const PixelFlow all = pixel_flow(from, key.depth, to, nullptr);
  const FlowCheck d = check_flow(from, key.depth, to, all);
  EXPECT_EQ(d.valid, key.color.size() - d.behind - d.outside);
  EXPECT_LE(d.max_error, 1e-3);
}

TEST(PixelFlow, GeneralMotionMatchesTheAnalyticProjection) {
  expect_exact_flow(kFrom, look(V3d(0.3, -0.1, 0.2), V3d(0.1, 0.0, 1.2), 160, 120));
}

TEST(PixelFlow, ForwardMotionWithTheEpipoleInside) {
  const Camera to = look(V3d(0.1, -0.05, 0.8), V3d(0.1, 0.0, 1.8), 160, 120);
  const Epipole ep = epipole(kFrom, to);
  ASSERT_GT(ep.w, 0);
  ASSERT_TRUE(ep.x > 0 && ep.x < 160 && ep.y > 0 && ep.y < 120);
  expect_exact_flow(kFrom, to);
}

TEST(PixelFlow, BackwardMotionWithTheEpipoleInside) {
  const Camera to = look(V3d(-0.1, 0.05, -0.8), V3d(-0.1, 0.1, 0.2), 160, 120);
  const Epipole ep = epipole(kFrom, to);
  ASSERT_LT(ep.w, 0);
  ASSERT_TRUE(ep.x > 0 && ep.x < 160 && ep.y > 0 && ep.y < 120);
  expect_exact_flow(kFrom, to);
}

TEST(PixelFlow, PureRotation) {
  const Camera to = look(V3d(0, 0, 0), V3d(0.2, -0.1, 1), 160, 120, 50);
  expect_exact_flow(kFrom, to);
  // No parallax: the flow does not depend on depth at all.
  const Frame key = testing::overlapping_boards().render(kFrom);
  const PixelFlow f = pixel_flow(kFrom, key.depth, to, nullptr);
  const PixelFlow g = pixel_flow(
      kFrom, Plane<float>(160, 120, std::numeric_limits<float>::infinity()), to, nullptr);
  for (std::size_t i = 0; i < f.offset.size(); ++i) {
    ASSERT_EQ(f.valid[i], g.valid[i]);
    ASSERT_NEAR(f.offset[i].x, g.offset[i].x, 1e-4);
    ASSERT_NEAR(f.offset[i].y, g.offset[i].y, 1e-4);
  }
}

TEST(PixelFlow, NoMotionIsZeroAndValidEverywhere) {
  const Frame key = testing::overlapping_boards().render(kFrom);
  const PixelFlow f = pixel_flow(kFrom, key.depth, kFrom, &key.depth);
  EXPECT_EQ(f.valid_count, key.depth.size());
  for (std::size_t i = 0; i < f.offset.size(); ++i) {
    ASSERT_LT(std::abs(f.offset[i].x), 1e-6f);
    ASSERT_LT(std::abs(f.offset[i].y), 1e-6f);
  }
}

TEST(PixelFlow, PointsBehindTheOtherCameraAreInvalid) {
  // Past boards 2 and 3 and most of the floor.
  const Camera to = look(V3d(0.0, 0.0, 4.5), V3d(0.0, 0.05, 5.5), 160, 120);
  const SyntheticScene scene = testing::overlapping_boards();
  const Frame key = scene.render(kFrom);
  const PixelFlow f = pixel_flow(kFrom, key.depth, to, nullptr);
  const FlowCheck c = check_flow(kFrom, key.depth, to, f);
  EXPECT_GT(c.behind, 1000u);
  for (std::size_t i = 0; i < f.valid.size(); ++i)
    if (key.id[i] == 4 || key.id[i] == 5) {
      EXPECT_EQ(f.valid[i], 0);
    }
  expect_exact_flow(kFrom, to);
}

TEST(PixelFlow, BackgroundMovesByTheRotationAlone) {
  SyntheticScene scene;
  scene.add(V3d(0, 0, 5), V3d(1, 0, 0), V3d(0, 1, 0), 0.6, 0.6);
  const Frame key = scene.render(kFrom);
  // A long translation: a point at any finite depth would move, the sky does not.
  const Camera shifted = look(V3d(40, -3, 25), V3d(40, -2.95, 26), 160, 120);
  const PixelFlow f = pixel_flow(kFrom, key.depth, shifted, nullptr);
  for (std::size_t i = 0; i < f.valid.size(); ++i) {
    if (key.id[i] != 0) continue;
    ASSERT_EQ(f.valid[i], 1);
    ASSERT_LT(std::abs(f.offset[i].x) + std::abs(f.offset[i].y), 1e-4f);
  }
  expect_exact_flow(kFrom, look(V3d(0.4, 0.1, -0.3), V3d(0.6, 0.1, 0.7), 160, 120),
                    scene);
}

TEST(PixelFlow, AGrazingFloorStaysVisible) {
  // Half a metre above an endless floor, looking along it: one pixel spans metres of
  // depth near the horizon, where a purely relative tolerance would call the floor
  // occluded.
  SyntheticScene scene;
  scene.add(V3d(0, 0.5, 0), V3d(1, 0, 0), V3d(0, 0, 1), 1e4, 1e4);
  const Camera from = look(V3d(0, 0, 0), V3d(0, 0.08, 1), 160, 120);
  for (const Camera& to :
       {look(V3d(0.05, 0, 0.3), V3d(0.1, 0.07, 1.3), 160, 120),
        look(V3d(-0.2, 0.02, -0.4), V3d(-0.25, 0.09, 0.6), 160, 120)}) {
    const Frame key = scene.render(from), other = scene.render(to);
    const FlowCheck c =
        check_flow(from, key.depth, to, pixel_flow(from, key.depth, to, &other.depth),
                   &scene, &other);
    EXPECT_EQ(c.disagree, 0u);
    EXPECT_LE(c.max_error, 1e-3);
  }
}

TEST(PixelFlow, OddSizes641x479) {
  const Camera from = look(V3d(0, 0, 0), V3d(0, 0.05, 1), 641, 479);
  expect_exact_flow(from, look(V3d(0.2, -0.1, 0.3), V3d(0.1, 0.0, 1.3), 641, 479));
  expect_exact_flow(from, look(V3d(0.2, -0.1, 0.3), V3d(0.1, 0.0, 1.3), 317, 239));
}

TEST(PixelFlow, StaysExactTenKilometresFromTheOrigin) {
  const V3d far(7000, 3000, -6500);  // 9.99 km
  const SyntheticScene scene = testing::overlapping_boards().moved(far);
  const Camera from = look(far + V3d(0, 0, 0), far + V3d(0, 0.05, 1), 160, 120);
  const Camera to = look(far + V3d(0.3, -0.1, 0.2), far + V3d(0.1, 0.0, 1.2), 160, 120);
  expect_exact_flow(from, to, scene);

  // The same reprojection through float world coordinates misses by far more: the test
  // above can fail.
  const Frame key = scene.render(from);
  double worst = 0;
  for (int y = 0; y < 120; y += 3)
    for (int x = 0; x < 160; x += 3) {
      const V3d p = from.unproject(x + 0.5, y + 0.5, key.depth(x, y));
      const V3f pf(static_cast<float>(p.x), static_cast<float>(p.y),
                   static_cast<float>(p.z));
      const V3f ef(static_cast<float>(to.eye.x), static_cast<float>(to.eye.y),
                   static_cast<float>(to.eye.z));
      const V3f d = pf - ef;
      const V3f r(static_cast<float>(to.right().x), static_cast<float>(to.right().y),
                  static_cast<float>(to.right().z));
      const V3f f(static_cast<float>(to.forward().x), static_cast<float>(to.forward().y),
                  static_cast<float>(to.forward().z));
      const double uf = to.cx + to.focal * double(d.dot(r)) / double(d.dot(f));
      worst = std::max(worst, std::abs(uf - to.project(p).x));
    }
  std::printf("  float world-space reprojection at 10 km: max error %.3f px\n", worst);
  EXPECT_GT(worst, 1e-2);
}

TEST(PixelFlow, RayTracedDepthNearTheOriginAndMovedTenKilometres) {
  // The Cornell box's traced depth; then both cameras and the points moved by 10 km in
  // double: the flow must not notice.
  const Scene scene = make_cornell_box();
  TraceOptions options;
  options.light_samples = 1;
  options.indirect_rays = 0;
  const Tracer tracer(scene, options);
  const CameraPath path = cornell_path();
  Frame frame(20, path.pose(20).camera(96, 72)), next(21, path.pose(21).camera(96, 72));
  tracer.trace(frame);
  tracer.trace(next);
  const FlowCheck near =
      check_flow(frame.camera, frame.depth, next.camera,
                 pixel_flow(frame.camera, frame.depth, next.camera, &next.depth));
  EXPECT_LE(near.max_error, 1e-3);
  EXPECT_GT(near.valid, frame.depth.size() * 9 / 10);
  const V3d far(-8000, 1500, 5800);
  Camera a = frame.camera, b = next.camera;
  a.eye += far;
  b.eye += far;
  const PixelFlow moved = pixel_flow(a, frame.depth, b, &next.depth);
  const FlowCheck c = check_flow(a, frame.depth, b, moved);
  EXPECT_LE(c.max_error, 1e-3);
  EXPECT_EQ(c.valid, near.valid);
}

TEST(PixelFlow, FrameFlowAndImageVelocity) {
  const SyntheticScene scene = testing::overlapping_boards();
  const Camera prev = look(V3d(-0.05, 0, 0), V3d(-0.05, 0.05, 1), 160, 120);
  const Camera next = look(V3d(0.05, 0, 0.02), V3d(0.05, 0.05, 1.02), 160, 120);
  const Frame f = scene.render(kFrom), fp = scene.render(prev), fn = scene.render(next);
  const FrameFlow flow = frame_flow(kFrom, f.depth, &prev, &fp.depth, &next, &fn.depth);
  const Plane<V2f> vel = image_velocity(flow);
  for (std::size_t i = 0; i < vel.size(); ++i) {
    const bool fv = flow.forward.valid[i], bv = flow.backward.valid[i];
    const V2f expected = fv && bv
                             ? (flow.forward.offset[i] - flow.backward.offset[i]) * 0.5f
                         : fv ? flow.forward.offset[i]
                         : bv ? -flow.backward.offset[i]
                              : V2f(0, 0);
    ASSERT_EQ(vel[i], expected);
  }
  // Moving right, the scene moves left in the image.
  EXPECT_LT(vel(80, 60).x, 0.0f);
  // The first frame of a walkthrough has no previous one.
  const FrameFlow first = frame_flow(kFrom, f.depth, nullptr, nullptr, &next, &fn.depth);
  EXPECT_EQ(first.backward.valid_count, 0u);
  EXPECT_EQ(first.forward.valid_count, flow.forward.valid_count);
}

TEST(PixelFlow, ThreadCountDoesNotChangeABit) {
  const Frame key = testing::overlapping_boards().render(kFrom);
  const Camera to = look(V3d(0.3, -0.1, 0.2), V3d(0.1, 0.0, 1.2), 160, 120);
  const Frame other = testing::overlapping_boards().render(to);
  FlowOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const PixelFlow a = pixel_flow(kFrom, key.depth, to, &other.depth, one);
  const PixelFlow b = pixel_flow(kFrom, key.depth, to, &other.depth, three);
  EXPECT_EQ(std::memcmp(a.offset.data(), b.offset.data(), a.offset.bytes()), 0);
  EXPECT_EQ(std::memcmp(a.valid.data(), b.valid.data(), a.valid.bytes()), 0);
}

}  // namespace
}  // namespace wt
