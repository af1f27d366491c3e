// The forward warp against the analytic truth of the destination camera: the identity,
// pure rotation, forward and backward motion with the epipole inside the image, points
// behind the destination camera, the background, surfaces seen from their other side,
// odd image sizes; adaptive splats against 1x1; confidence; thread-count determinism.
#include "engine/warp/forward_warp.hpp"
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

struct Accuracy {
  std::size_t compared = 0, wrong_surface = 0, wrong_seen = 0, holes = 0, holes_seen = 0;
  double max_color = 0, rms_color = 0, max_depth = 0;  // absolute colour, relative depth
};

// Whether the point a destination pixel shows was visible to the source, away from the
// source's edges: only then could a warp know it.
bool seen_by_source(const Frame& key, const Plane<std::uint8_t>& key_edge,
                    const Frame& truth, int x, int y) {
  const std::size_t i = static_cast<std::size_t>(y * truth.width() + x);
  double z = 0;
  V2d s;
  if (truth.id[i]) {
    s = key.camera.project(truth.camera.unproject(x + 0.5, y + 0.5, truth.depth[i]), &z);
  } else {
    const V3d dir = truth.camera.ray_direction(x + 0.5, y + 0.5);
    s = key.camera.project(key.camera.eye + dir, &z);
  }
  if (!(z > 0 && s.x >= 0 && s.y >= 0 && s.x < key.width() && s.y < key.height()))
    return false;
  const int sx = static_cast<int>(s.x), sy = static_cast<int>(s.y);
  if (key_edge(sx, sy) || key.id(sx, sy) != truth.id[i]) return false;
  return truth.id[i] == 0 || std::abs(key.depth(sx, sy) - z) < 0.01 * z;
}

// Compares a warp with the destination's truth, away from its edges.
Accuracy compare_with_truth(const SyntheticScene& scene, const Frame& key,
                            const WarpedImage& wi) {
  const Frame truth = scene.render(wi.camera);
  const Plane<std::uint8_t> edge = testing::near_edges(truth.depth, truth.id, 2);
  const Plane<std::uint8_t> key_edge = testing::near_edges(key.depth, key.id, 2);
  Accuracy a;
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      const std::size_t i = static_cast<std::size_t>(y * truth.width() + x);
      EXPECT_TRUE(std::isfinite(wi.color[i].x) && std::isfinite(wi.color[i].y) &&
                  std::isfinite(wi.color[i].z));
      EXPECT_FALSE(std::isnan(wi.depth[i]));
      EXPECT_GT(wi.depth[i], 0.0f);
      if (!wi.covered[i]) {
        ++a.holes;
        a.holes_seen += seen_by_source(key, key_edge, truth, x, y);
        continue;
      }
      if (edge[i]) continue;
      ++a.compared;
      if (wi.id[i] != truth.id[i]) {
        ++a.wrong_surface;
        a.wrong_seen += seen_by_source(key, key_edge, truth, x, y);
        continue;
      }
      const V3f d = wi.color[i] - truth.color[i];
      a.max_color = std::max({a.max_color, std::abs(double(d.x)), std::abs(double(d.y)),
                              std::abs(double(d.z))});
      a.rms_color += double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z;
      if (truth.id[i])
        a.max_depth =
            std::max(a.max_depth, std::abs(double(wi.depth[i]) / truth.depth[i] - 1.0));
      else
        EXPECT_TRUE(std::isinf(wi.depth[i]));
    }
  a.rms_color = std::sqrt(
      a.rms_color /
      (3.0 * std::max<double>(1.0, static_cast<double>(a.compared - a.wrong_surface))));
  std::printf(
      "  compared %zu, wrong surface %zu (%zu seen by the source), holes %zu (%zu seen), "
      "colour error max "
      "%.2e rms %.2e, max depth error %.2e\n",
      a.compared, a.wrong_surface, a.wrong_seen, a.holes, a.holes_seen, a.max_color,
      a.rms_color, a.max_depth);
  return a;
}

const Camera kFrom = look(V3d(0, 0, 0), V3d(0, 0.05, 1), 160, 120);

TEST(ForwardWarp, NoMotionIsTheIdentity) {
  const Frame key = testing::overlapping_boards().render(kFrom);
  const WarpedImage wi = warp(key, kFrom);
  EXPECT_EQ(wi.covered_count, key.color.size());
  for (std::size_t i = 0; i < key.color.size(); ++i) {
    ASSERT_EQ(wi.covered[i], 1);
    ASSERT_EQ(wi.color[i], key.color[i]) << i;
    ASSERT_EQ(wi.id[i], key.id[i]);
    ASSERT_EQ(wi.normal[i], key.normal[i]);
    ASSERT_EQ(wi.confidence[i], 1.0f);
    if (std::isinf(key.depth[i]))
      ASSERT_TRUE(std::isinf(wi.depth[i]));
    else
      ASSERT_NEAR(wi.depth[i], key.depth[i], 1e-6f * key.depth[i]);
  }
}

TEST(ForwardWarp, PureRotationHasNoParallax) {
  const SyntheticScene scene = testing::overlapping_boards();
  const Frame key = scene.render(kFrom);
  const Camera to = look(V3d(0, 0, 0), V3d(0.12, -0.04, 1), 160, 120, 55);
  const Accuracy a = compare_with_truth(scene, key, warp(key, to));
  EXPECT_EQ(a.wrong_surface, 0u);
  EXPECT_EQ(a.holes_seen, 0u) << "holes only where the source did not look";
  EXPECT_LT(a.rms_color, 1e-3);
  EXPECT_LT(a.max_color, 0.03);  // half a pixel of extrapolation at the source's border
  EXPECT_LT(a.max_depth, 1e-5);
}

void expect_accurate_warp(const Camera& to,
                          const SyntheticScene& scene = testing::overlapping_boards(),
                          const Camera& from = kFrom) {
  const Frame key = scene.render(from);
  const Accuracy a = compare_with_truth(scene, key, warp(key, to));
  EXPECT_EQ(a.wrong_seen, 0u)
      << "a surface the source saw resolved wrongly, away from edges";
  EXPECT_LE(a.holes_seen, a.compared / 500 + 2)
      << "holes where the source saw the surface";
  EXPECT_LT(a.rms_color, 2e-3);
  EXPECT_LT(a.max_color, 0.03);
  EXPECT_LT(a.max_depth, 1e-5);
}

TEST(ForwardWarp, ForwardMotionWithTheEpipoleInside) {
  const Camera to = look(V3d(0.1, -0.05, 0.6), V3d(0.1, 0.0, 1.6), 160, 120);
  ASSERT_GT(epipole(kFrom, to).w, 0);
  expect_accurate_warp(to);
}

TEST(ForwardWarp, BackwardMotionWithTheEpipoleInside) {
  const Camera to = look(V3d(-0.1, 0.05, -0.6), V3d(-0.1, 0.1, 0.4), 160, 120);
  ASSERT_LT(epipole(kFrom, to).w, 0);
  expect_accurate_warp(to);
}

TEST(ForwardWarp, SidewaysMotionAndTurn) {
  expect_accurate_warp(look(V3d(0.3, -0.1, 0.1), V3d(0.1, -0.05, 1.1), 160, 120));
}

TEST(ForwardWarp, OddSizes641x479) {
  const Camera from = look(V3d(0, 0, 0), V3d(0, 0.05, 1), 641, 479);
  expect_accurate_warp(look(V3d(0.2, -0.1, 0.3), V3d(0.1, 0.0, 1.3), 641, 479),
                       testing::overlapping_boards(), from);
  // Source and destination sizes may differ as well.
  expect_accurate_warp(look(V3d(0.2, -0.1, 0.3), V3d(0.1, 0.0, 1.3), 317, 239),
                       testing::overlapping_boards(), from);
}

TEST(ForwardWarp, PointsBehindTheDestinationAreDropped) {
  // The destination stands past the nearest boards and most of the floor the source sees.
  const SyntheticScene scene = testing::overlapping_boards();
  const Frame key = scene.render(kFrom);
  const Camera to = look(V3d(0.0, 0.0, 4.5), V3d(0.0, 0.05, 5.5), 160, 120);
  const WarpedImage wi = warp(key, to);
  const Accuracy a = compare_with_truth(scene, key, wi);
  // Board 1, close ahead, is partly unknown (board 2 hid it from the source): the wall
  // shows through there, which no warp can know; nothing the source saw is wrong.
  EXPECT_EQ(a.wrong_seen, 0u);
  // Nothing that lay behind the destination (boards 2 and 3 at z <= 4.5) appears in it.
  for (std::size_t i = 0; i < wi.id.size(); ++i)
    if (wi.covered[i]) {
      EXPECT_TRUE(wi.id[i] != 4 && wi.id[i] != 5) << i;
    }
}

TEST(ForwardWarp, BackgroundMovesByTheRotationAlone) {
  // Only a board against an empty sky: translation leaves the sky in place, a turn moves
  // it like a homography; never a NaN from an infinite depth.
  SyntheticScene scene;
  scene.add(V3d(0, 0, 5), V3d(1, 0, 0), V3d(0, 1, 0), 0.6, 0.6);
  const Frame key = scene.render(kFrom);
  const Camera moved = look(V3d(0.4, 0.1, -0.3), V3d(0.4, 0.15, 0.7), 160, 120);
  const WarpedImage wi = warp(key, moved);
  const Frame truth = scene.render(moved);
  const Plane<std::uint8_t> edge = testing::near_edges(truth.depth, truth.id, 2);
  for (std::size_t i = 0; i < wi.id.size(); ++i) {
    // Sky the source saw (at the same pixel: a translation does not move it).
    if (truth.id[i] != 0 || edge[i] || key.id[i] != 0) continue;
    EXPECT_EQ(wi.covered[i], 1);
    EXPECT_EQ(wi.id[i], 0u);
    EXPECT_TRUE(std::isinf(wi.depth[i]));
  }
  const Accuracy a = compare_with_truth(
      scene, key, warp(key, look(V3d(0.4, 0.1, -0.3), V3d(0.6, 0.1, 0.7), 160, 120)));
  EXPECT_EQ(a.wrong_surface, 0u);
}

TEST(ForwardWarp, SurfacesSeenFromTheirOtherSideBecomeHoles) {
  // The destination looks at the slanted board from behind: its shading there is unknown.
  const SyntheticScene scene = testing::overlapping_boards();
  const Frame key = scene.render(kFrom);
  const Camera to = look(V3d(0.2, 0.4, 3.8), V3d(1.2, 0.4, 3.0), 160, 120);
  const WarpedImage wi = warp(key, to);
  const Frame truth = scene.render(to);
  std::size_t board = 0;
  for (std::size_t i = 0; i < wi.id.size(); ++i) {
    if (truth.id[i] != 5) continue;
    ++board;
    EXPECT_FALSE(wi.covered[i] && wi.id[i] == 5) << i;
  }
  EXPECT_GT(board, 100u);
}

TEST(ForwardWarp, AdaptiveSplatsCloseTheHolesOfForwardMotion) {
  const SyntheticScene scene = testing::overlapping_boards();
  const Frame key = scene.render(kFrom);
  const Camera to = look(V3d(0.0, 0.0, 1.0), V3d(0.0, 0.05, 2.0), 160, 120);
  WarpOptions one;
  one.splat = SplatSize::Fixed;
  const WarpedImage fixed = warp(key, to, one), adaptive = warp(key, to);
  const std::size_t n = key.color.size();
  std::printf("  holes: %zu with 1x1 splats, %zu adaptive (of %zu)\n",
              n - fixed.covered_count, n - adaptive.covered_count, n);
  EXPECT_GT(n - fixed.covered_count, 5 * (n - adaptive.covered_count));
  const Accuracy a = compare_with_truth(scene, key, adaptive);
  EXPECT_LE(a.holes_seen, a.compared / 500 + 2);
}

TEST(ForwardWarp, ConfidenceIsTheInverseFootprint) {
  // Moving toward the far wall by a third of its distance magnifies it by 1.5 on each
  // axis: footprint 2.25, confidence 1 / 2.25. Moving away compresses: confidence 1.
  SyntheticScene wall;
  wall.add(V3d(0, 0, 6), V3d(1, 0, 0), V3d(0, 1, 0), 100, 100);
  const Camera front = look(V3d(0, 0, 0), V3d(0, 0, 1), 160, 120);
  const Frame key = wall.render(front);
  const WarpedImage nearer = warp(key, look(V3d(0, 0, 2), V3d(0, 0, 3), 160, 120));
  const WarpedImage farther = warp(key, look(V3d(0, 0, -2), V3d(0, 0, 3), 160, 120));
  for (int y = 30; y < 90; y += 7)
    for (int x = 40; x < 120; x += 9) {
      EXPECT_NEAR(nearer.confidence(x, y), 1.0 / 2.25, 1e-4);
      EXPECT_EQ(farther.confidence(x, y), 1.0f);
    }
}

TEST(ForwardWarp, ThreadCountDoesNotChangeABit) {
  const Frame key = testing::overlapping_boards().render(kFrom);
  const Camera to = look(V3d(0.2, -0.1, 0.5), V3d(0.1, 0.0, 1.5), 160, 120);
  WarpOptions one, two, three;
  one.threads = 1;
  two.threads = 2;
  three.threads = 3;
  const WarpedImage a = warp(key, to, one), b = warp(key, to, two),
                    c = warp(key, to, three);
  for (const WarpedImage* x : {&b, &c}) {
    EXPECT_EQ(std::memcmp(a.color.data(), x->color.data(), a.color.bytes()), 0);
    EXPECT_EQ(std::memcmp(a.depth.data(), x->depth.data(), a.depth.bytes()), 0);
    EXPECT_EQ(std::memcmp(a.id.data(), x->id.data(), a.id.bytes()), 0);
    EXPECT_EQ(
        std::memcmp(a.confidence.data(), x->confidence.data(), a.confidence.bytes()), 0);
    EXPECT_EQ(std::memcmp(a.covered.data(), x->covered.data(), a.covered.bytes()), 0);
  }
}

TEST(ForwardWarp, ReusedOutputAndWorkspaceGiveTheSameResult) {
  const Frame key = testing::overlapping_boards().render(kFrom);
  const Camera to = look(V3d(0.2, -0.1, 0.5), V3d(0.1, 0.0, 1.5), 160, 120);
  WarpWorkspace ws;
  WarpedImage out;
  warp(key, look(V3d(-0.3, 0, 0), V3d(0, 0, 1), 160, 120), out, {}, &ws);
  warp(key, to, out, {}, &ws);
  const WarpedImage fresh = warp(key, to);
  EXPECT_EQ(std::memcmp(out.color.data(), fresh.color.data(), out.color.bytes()), 0);
  EXPECT_EQ(std::memcmp(out.depth.data(), fresh.depth.data(), out.depth.bytes()), 0);
  EXPECT_EQ(out.covered_count, fresh.covered_count);
}

}  // namespace
}  // namespace wt
