#include "engine/scene/camera_path.hpp"

#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

namespace wt {
namespace {

using Imath::V3d;

PathKey key(double frame, V3d eye, V3d target, double fov = 60, V3d up = V3d(0, 1, 0)) {
  PathKey k;
  k.frame = frame;
  k.eye = eye;
  k.target = target;
  k.up = up;
  k.fov = fov;
  return k;
}

CameraPath curved_path() {
  return CameraPath(
      {key(0, {0, 1.6, 0}, {0, 1.6, -1}, 60), key(20, {1, 1.6, -2}, {1.5, 1.5, -3}, 50),
       key(45, {3, 1.7, -3}, {4, 1.6, -3.5}, 70),
       key(60, {5, 1.6, -5}, {5, 1.6, -6}, 60)},
      30, "test path");
}

bool finite(const V3d& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Message of the wt::Error that `f` throws ("" when none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CameraPath, PoseHitsEveryKeyExactly) {
  const CameraPath path = curved_path();
  for (const PathKey& k : path.keys()) {
    const CameraPose p = path.pose(k.frame);
    EXPECT_EQ(p.eye, k.eye);
    EXPECT_EQ(p.target, k.target);
    EXPECT_EQ(p.fov, k.fov);
    EXPECT_NEAR((p.up - k.up.normalized()).length(), 0.0, 1e-15);
  }
}

TEST(CameraPath, PoseIsClampedToTheKeysRange) {
  const CameraPath path({key(10, {0, 0, 0}, {0, 0, 1}), key(20, {1, 0, 0}, {1, 0, 1})},
                        30, "p");
  EXPECT_EQ(path.pose(0).eye, V3d(0, 0, 0));
  EXPECT_EQ(path.pose(-5).eye, V3d(0, 0, 0));
  EXPECT_EQ(path.pose(500).eye, V3d(1, 0, 0));
}

TEST(CameraPath, InterpolatesFovLinearly) {
  const CameraPath path = curved_path();
  EXPECT_DOUBLE_EQ(path.pose(10).fov, 55.0);
  EXPECT_DOUBLE_EQ(path.pose(52.5).fov, 65.0);
}

TEST(CameraPath, TwoKeysGiveAStraightLine) {
  // Reflected phantom ends make the two-key spline the chord itself.
  const CameraPath path({key(0, {0, 0, 0}, {0, 0, 1}), key(10, {2, 4, 6}, {2, 4, 7})}, 30,
                        "p");
  for (double f : {2.5, 5.0, 7.5}) {
    const V3d e = path.pose(f).eye;
    EXPECT_NEAR((e - V3d(2, 4, 6) * (f / 10)).length(), 0.0, 1e-12) << f;
  }
}

// Velocity just before and just after frame f by central differences.
std::pair<V3d, V3d> velocities(const CameraPath& path, double f) {
  const double h = 1e-4;
  const V3d before = (path.pose(f - h).eye - path.pose(f - 2 * h).eye) / h;
  const V3d after = (path.pose(f + 2 * h).eye - path.pose(f + h).eye) / h;
  return {before, after};
}

TEST(CameraPath, EvenlySpacedKeysGiveAContinuousVelocity) {
  // Keys a unit chord apart on a quarter circle, one every 10 frames: knot and frame
  // spacing agree, so the spline is C1 in frames.
  std::vector<PathKey> keys;
  for (int i = 0; i < 5; ++i) {
    const double a = i * 0.3;
    keys.push_back(key(10.0 * i, {std::cos(a) * 5, 1, std::sin(a) * 5}, {0, 1, 0}));
  }
  const CameraPath path(keys, 30, "circle");
  for (double f : {10.0, 20.0, 30.0}) {
    const auto [before, after] = velocities(path, f);
    EXPECT_NEAR((before - after).length() / after.length(), 0.0, 1e-3)
        << "at frame " << f;
  }
}

TEST(CameraPath, TangentDirectionIsContinuousAtKeys) {
  // With uneven spacing the speed may change at a key, its direction may not (G1).
  const CameraPath path = curved_path();
  for (double f : {20.0, 45.0}) {
    const auto [before, after] = velocities(path, f);
    const double cosine = before.normalized().dot(after.normalized());
    EXPECT_GT(cosine, 1.0 - 1e-5) << "at frame " << f;
  }
}

TEST(CameraPath, CameraAtRestGivesAConstantPoseWithoutNaN) {
  const V3d eye(1, 2, 3), target(1, 2, 4);
  const CameraPath path({key(0, eye, target), key(10, eye, target), key(20, eye, target)},
                        30, "rest");
  for (double f = 0; f <= 20; f += 0.37) {
    const CameraPose p = path.pose(f);
    EXPECT_EQ(p.eye, eye) << f;
    EXPECT_EQ(p.target, target) << f;
    EXPECT_EQ(p.up, V3d(0, 1, 0)) << f;
  }
}

TEST(CameraPath, PausesAndNearlyCoincidentKeysStayFinite) {
  // A pause (two equal eyes) between moves, and keys 1e-13 apart: zero and tiny knot
  // spacing.
  const CameraPath path(
      {key(0, {0, 0, 0}, {0, 0, 1}), key(10, {1, 0, 0}, {1, 0, 1}),
       key(20, {1, 0, 0}, {1, 0, 1}), key(30, {1 + 1e-13, 0, 0}, {1, 0, 1}),
       key(40, {3, 0, 1}, {3, 0, 2})},
      30, "pause");
  for (double f = 0; f <= 40; f += 0.25) {
    const CameraPose p = path.pose(f);
    ASSERT_TRUE(finite(p.eye) && finite(p.target) && finite(p.up) && std::isfinite(p.fov))
        << f;
    EXPECT_NO_THROW(p.camera(64, 48)) << f;
  }
  EXPECT_EQ(path.pose(15).eye, V3d(1, 0, 0));  // the pause holds exactly
}

TEST(CameraPath, FarFromTheOriginMovesLikeNearIt) {
  // Centimetre steps 10 km away: the spline must not lose them to cancellation.
  auto path_at = [](V3d o) {
    return CameraPath(
        {key(0, o, o + V3d(0, 0, 1)), key(10, o + V3d(0.01, 0, 0), o + V3d(0.01, 0, 1)),
         key(20, o + V3d(0.02, 0, 0.01), o + V3d(0.02, 0, 1))},
        30, "far");
  };
  const V3d far(1e4, 0, 1e4);
  const CameraPath near_path = path_at(V3d(0, 0, 0)), far_path = path_at(far);
  for (double f = 0; f <= 20; f += 0.5)
    EXPECT_NEAR(((far_path.pose(f).eye - far) - near_path.pose(f).eye).length(), 0.0,
                1e-9)
        << f;
}

TEST(CameraPath, FrameCountIsLastKeyPlusOne) {
  EXPECT_EQ(curved_path().frame_count(), 61);
  const CameraPath path({key(0, {0, 0, 0}, {0, 0, 1}), key(9.6, {1, 0, 0}, {1, 0, 1})},
                        30, "p");
  EXPECT_EQ(path.frame_count(), 11);
}

TEST(CameraPath, RefusesInvalidKeysNamingOriginAndKey) {
  const V3d o(0, 0, 0), z(0, 0, 1);
  auto make = [](std::vector<PathKey> keys, double fps = 30) {
    return [=] { CameraPath(keys, fps, "walk.json"); };
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::function<void()> f;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {make({key(0, o, z)}), "at least 2 keys"},
      {make({}), "at least 2 keys"},
      {make({key(0, o, z), key(10, o, z), key(10, o, z)}),
       "key 2: duplicate key frame 10"},
      {make({key(5, o, z), key(5, o, z)}), "zero-length path"},
      {make({key(0, o, z), key(20, o, z), key(10, o, z)}),
       "key 2: frame 10 comes before"},
      {make({key(0, o, z), key(10, V3d(nan, 0, 0), z)}), "key 1: eye is not finite"},
      {make({key(0, o, z), key(10, o, V3d(0, inf, 0))}), "key 1: target is not finite"},
      {make({key(nan, o, z), key(10, o, z)}), "key 0: frame is not finite"},
      {make({key(-1, o, z), key(10, o, z)}), "key 0: frame -1 is negative"},
      {make({key(0, o, z), key(10, o, z, 0)}), "key 1: fov 0 is outside"},
      {make({key(0, o, z, 180), key(10, o, z)}), "key 0: fov 180 is outside"},
      {make({key(0, o, z, inf), key(10, o, z)}), "key 0: fov is not finite"},
      {make({key(0, o, z), key(10, z, z)}), "key 1: eye and target coincide"},
      {make({key(0, o, z), key(10, o, z, 60, V3d(0, 0, 2))}),
       "key 1: up is zero or parallel"},
      {make({key(0, o, z, 60, V3d(0, 0, 0)), key(10, o, z)}),
       "key 0: up is zero or parallel"},
      {make({key(0, o, z), key(10, o, z)}, 0), "fps must be"},
      {make({key(0, o, z), key(10, o, z)}, nan), "fps must be"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.f);
    EXPECT_NE(msg.find("walk.json"), std::string::npos)
        << "expected an error naming the origin: " << c.expect;
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "got '" << msg << "', expected '" << c.expect << "'";
  }
}

TEST(Walkthrough, LengthZeroKeepsThePathsFrames) {
  const Walkthrough w(curved_path(), 0, 1);
  EXPECT_EQ(w.frame_count(), 61);
  for (int i : {0, 17, 60}) EXPECT_EQ(w.path_frame(i), i);
  EXPECT_EQ(w.pose(20).eye, curved_path().keys()[1].eye);
}

TEST(Walkthrough, LengthResamplesFromFirstToLastKey) {
  const CameraPath original(
      {key(10, {0, 0, 0}, {0, 0, -1}), key(30, {2, 0, -1}, {2, 0, -2}),
       key(50, {4, 0, 0}, {4, 0, -1})},
      30, "p");
  const Walkthrough w(original, 9, 1);
  ASSERT_EQ(w.frame_count(), 9);
  EXPECT_EQ(w.pose(0).eye, original.keys().front().eye);
  EXPECT_EQ(w.pose(8).eye, original.keys().back().eye);
  // Frame i of the walkthrough is path frame 10 + i * 40 / 8.
  for (int i = 0; i < 9; ++i) {
    const CameraPose a = w.pose(i), b = original.pose(10 + i * 5.0);
    EXPECT_NEAR((a.eye - b.eye).length(), 0.0, 1e-12) << i;
    EXPECT_NEAR((a.target - b.target).length(), 0.0, 1e-12) << i;
  }
}

TEST(Walkthrough, LengthOneIsAStillOfTheFirstKey) {
  const Walkthrough w(curved_path(), 1, 3);
  EXPECT_EQ(w.frame_count(), 1);
  EXPECT_EQ(w.pose(0).eye, curved_path().keys().front().eye);
}

TEST(Walkthrough, RepeatPlaysForthAndBack) {
  const CameraPath path({key(0, {0, 0, 0}, {0, 0, 1}), key(3, {3, 0, 0}, {3, 0, 1})}, 30,
                        "p");
  const Walkthrough w(path, 0, 3);
  ASSERT_EQ(w.frame_count(), 3 * (4 - 1) + 1);
  const double expected[] = {0, 1, 2, 3, 2, 1, 0, 1, 2, 3};
  for (int j = 0; j < 10; ++j) EXPECT_EQ(w.path_frame(j), expected[j]) << j;
}

TEST(Walkthrough, RepeatOfAResampledPathUsesTheNewLength) {
  const Walkthrough w(curved_path(), 5, 2);
  ASSERT_EQ(w.frame_count(), 9);
  EXPECT_EQ(w.path_frame(4), 4);
  EXPECT_EQ(w.path_frame(5), 3);
  EXPECT_EQ(w.path_frame(8), 0);
  EXPECT_EQ(w.pose(8).eye, curved_path().keys().front().eye);
}

TEST(Walkthrough, RefusesBadArguments) {
  EXPECT_NE(error_of([] { Walkthrough(curved_path(), 0, 0); }).find("repeat"),
            std::string::npos);
  EXPECT_NE(error_of([] { Walkthrough(curved_path(), -3, 1); }).find("length"),
            std::string::npos);
  EXPECT_THROW(Walkthrough(CameraPath(), 0, 1), Error);
  EXPECT_THROW(Walkthrough(curved_path(), 0, 1 << 30), Error);  // overflows int frames
  const Walkthrough w(curved_path(), 0, 1);
  EXPECT_THROW(w.path_frame(-1), Error);
  EXPECT_THROW(w.path_frame(61), Error);
}

void expect_valid_default(const Imath::Box3f& box, V3d up) {
  const CameraPath path = default_path(box, up);
  EXPECT_EQ(path.frame_count(), 60);
  EXPECT_EQ(path.fps(), 30);
  for (int f = 0; f < path.frame_count(); ++f) {
    const CameraPose p = path.pose(f);
    ASSERT_NO_THROW(p.camera(64, 48)) << "frame " << f;
    EXPECT_EQ(p.fov, 60);
  }
}

TEST(DefaultPath, WalksAtEyeHeightTowardMinusZ) {
  const Imath::Box3f room(Imath::V3f(-5, 0, -10), Imath::V3f(5, 3, 10));
  expect_valid_default(room, {0, 1, 0});
  const CameraPath path = default_path(room, {0, 1, 0});
  const CameraPose first = path.pose(0), last = path.pose(59);
  EXPECT_NEAR(first.eye.y, 0.45 * 3, 1e-6);
  EXPECT_NEAR(first.eye.z, 0.40 * 20, 1e-6);
  EXPECT_NEAR(last.eye.z, 0.15 * 20, 1e-6);
  EXPECT_LT((first.target - first.eye).z, 0);
  EXPECT_LT((last.target - last.eye).z, 0);
  // The turn: from 5 degrees left of -z to 10 degrees right of it.
  const double yaw0 =
      std::atan2(-(first.target - first.eye).x, -(first.target - first.eye).z) * 180 /
      std::numbers::pi;
  const double yaw1 =
      std::atan2(-(last.target - last.eye).x, -(last.target - last.eye).z) * 180 /
      std::numbers::pi;
  EXPECT_NEAR(std::abs(yaw0), 5, 1e-6);
  EXPECT_NEAR(std::abs(yaw1), 10, 1e-6);
  EXPECT_LT(yaw0 * yaw1, 0);
}

TEST(DefaultPath, IsValidForFlatPointFarAndZUpBoxes) {
  expect_valid_default(Imath::Box3f(Imath::V3f(-1, 0, -1), Imath::V3f(1, 0, 1)),
                       {0, 1, 0});  // zero height
  expect_valid_default(Imath::Box3f(Imath::V3f(2, 2, 2), Imath::V3f(2, 2, 2)),
                       {0, 1, 0});  // a point
  expect_valid_default(Imath::Box3f(Imath::V3f(-1, 0, 5), Imath::V3f(1, 2, 5)),
                       {0, 1, 0});  // no depth
  expect_valid_default(
      Imath::Box3f(Imath::V3f(1e4, 0, 1e4), Imath::V3f(1e4 + 10, 3, 1e4 + 10)),
      {0, 1, 0});
  expect_valid_default(Imath::Box3f(Imath::V3f(-5, -10, 0), Imath::V3f(5, 10, 3)),
                       {0, 0, 1});
  const CameraPose p =
      default_path(Imath::Box3f(Imath::V3f(-1, 0, -1), Imath::V3f(1, 0, 1)), {0, 1, 0})
          .pose(0);
  EXPECT_GT(p.eye.y, 0.0);  // lifted off the plane
  const CameraPose zup =
      default_path(Imath::Box3f(Imath::V3f(-5, -10, 0), Imath::V3f(5, 10, 3)), {0, 0, 1})
          .pose(0);
  EXPECT_NEAR(zup.eye.z, 0.45 * 3, 1e-6);
  EXPECT_EQ(zup.up, V3d(0, 0, 1));
}

TEST(DefaultPath, RefusesAnEmptyBox) {
  EXPECT_THROW(default_path(Imath::Box3f(), {0, 1, 0}), Error);
}

TEST(Camera, ProjectUnprojectRoundTrip) {
  const Camera c = Camera::look_at({1, 2, 3}, {4, 1, -2}, {0, 1, 0}, 50, 640, 480);
  for (V3d world : {V3d(4, 1, -2), V3d(0, 0, -5), V3d(3, 4, -1), V3d(-2, 1.5, -4)}) {
    double depth = 0;
    const Imath::V2d uv = c.project(world, &depth);
    ASSERT_GT(depth, 0);
    EXPECT_NEAR(depth, c.to_camera(world).z, 1e-12);
    EXPECT_NEAR((c.unproject(uv.x, uv.y, depth) - world).length(), 0.0, 1e-9);
  }
}

TEST(Camera, TargetProjectsToThePrincipalPointAndUpIsImageUp) {
  const Camera c = Camera::look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90, 200, 100);
  const Imath::V2d centre = c.project({0, 0, -7});
  EXPECT_NEAR(centre.x, 100, 1e-9);
  EXPECT_NEAR(centre.y, 50, 1e-9);
  EXPECT_LT(c.project({0, 1, -7}).y, 50);   // y down in the image
  EXPECT_GT(c.project({1, 0, -7}).x, 100);  // world +x is to the right looking down -z
  // 90 degrees vertical: the top edge is at 45 degrees.
  EXPECT_NEAR(c.project({0, 1, -1}).y, 0, 1e-9);
  EXPECT_NEAR(c.ray_direction(37, 11).dot(c.forward()), 1.0, 1e-12);
}

TEST(Camera, DegenerateCamerasThrow) {
  const V3d eye(0, 0, 0), target(0, 0, -1), up(0, 1, 0);
  EXPECT_THROW(Camera::look_at(eye, target, up, 0, 64, 48), Error);
  EXPECT_THROW(Camera::look_at(eye, target, up, 180, 64, 48), Error);
  EXPECT_THROW(Camera::look_at(eye, target, up, -10, 64, 48), Error);
  EXPECT_THROW(Camera::look_at(eye, target, V3d(0, 0, 3), 60, 64, 48),
               Error);  // up parallel
  EXPECT_THROW(Camera::look_at(eye, eye, up, 60, 64, 48), Error);
  EXPECT_THROW(Camera::look_at(eye, target, up, 60, 0, 48), Error);
  EXPECT_THROW(Camera::look_at(eye, target, up, std::nan(""), 64, 48), Error);
}

}  // namespace
}  // namespace wt
