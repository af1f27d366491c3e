// Derived frames never show a surface that the trace of the same camera does not
// (issues 17 and 21). The truth is the tracer's own primary hit at every pixel centre of
// the in-between camera: a derived pixel that was not traced must show the object the
// trace shows there (ids compared away from the trace's depth and id edges, where a
// one-pixel shift is a matter of sampling, not of visibility).
//
// Constructed walks where a warp is known to be tempted to show what is not there:
// - through a thin wall: the keyframe behind the wall sees the room beyond it, the
//   keyframe in front sees the wall up close, magnified past the splat's clamp;
// - grazing a wall a few centimetres away: its pixels are stretched along the walk;
// - a near object leaving the view: the earlier keyframe sees it large, the later one
//   not at all.
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/plan/segment_analysis.hpp"
#include "engine/scene/builder.hpp"
#include "engine/scene/camera_path.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/stream/visibility_probe.hpp"
#include "engine/util/error.hpp"
#include "tests/warp/image_checks.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <span>
#include <vector>

namespace wt {
namespace {

// A closed room 6 x 3 x 12 m with a lamp in its ceiling, a thin wall (2 cm) across it at
// z = 6 with a doorway-free span, and a sphere standing on the floor.
Scene room_with_thin_wall() {
  SceneBuilder b("room with a thin wall");
  Material white, red, green, lamp;
  white.diffuse = V3f(0.7f, 0.7f, 0.7f);
  red.diffuse = V3f(0.7f, 0.2f, 0.15f);
  green.diffuse = V3f(0.2f, 0.6f, 0.25f);
  lamp.kind = MaterialClass::Emissive;
  lamp.emission = V3f(12, 12, 12);
  const auto mw = b.add_material(white), mr = b.add_material(red),
             mg = b.add_material(green), ml = b.add_material(lamp);
  add_box(b.add_object("room", mw), V3f(-3, 0, 0), V3f(3, 3, 12), 0.5f);
  add_box(b.add_object("thin wall", mr), V3f(-2.5f, 0, 5.99f), V3f(2.5f, 2.6f, 6.01f),
          0.5f);
  add_sphere(b.add_object("sphere", mg), V3f(0.8f, 0.5f, 9.0f), 0.5f, 32, 16);
  add_quad(b.add_object("lamp in front", ml), V3f(-0.5f, 2.99f, 2.5f),
           V3f(0.5f, 2.99f, 2.5f), V3f(0.5f, 2.99f, 3.5f), V3f(-0.5f, 2.99f, 3.5f));
  add_quad(b.add_object("lamp behind", ml), V3f(-0.5f, 2.99f, 8.5f),
           V3f(0.5f, 2.99f, 8.5f), V3f(0.5f, 2.99f, 9.5f), V3f(-0.5f, 2.99f, 9.5f));
  return b.finish();
}

CameraPath straight_walk(Imath::V3d from, Imath::V3d to, Imath::V3d look, int frames) {
  const Imath::V3d up(0, 1, 0);
  return CameraPath({{0, from, from + look, up, 60},
                     {static_cast<double>(frames - 1), to, to + look, up, 60}},
                    30.0, "visibility test walk");
}

struct Visibility {
  std::size_t measured = 0, wrong = 0;
  int worst_frame = -1;
  double worst_share = 0;
};

// Every frame strictly between keyframes a and b, derived and compared with its trace.
Visibility derived_against_traces(const Scene& scene, const CameraPath& path, int a,
                                  int b, int w, int h) {
  TraceOptions topt;
  topt.threads = 2;
  topt.light_samples = 8;
  topt.indirect_rays = 0;
  const Tracer tracer(scene, topt);
  Frame key_a(a, path.pose(a).camera(w, h)), key_b(b, path.pose(b).camera(w, h));
  tracer.trace(key_a);
  tracer.trace(key_b);
  Visibility v;
  for (int m = a + 1; m < b; ++m) {
    Frame truth(m, path.pose(m).camera(w, h));
    tracer.trace(truth);
    const Frame derived = derive_frame(m, truth.camera, key_a, key_b, tracer, {});
    const Plane<std::uint8_t> edge = testing::near_edges(truth.depth, truth.id, 1);
    std::size_t measured = 0, wrong = 0;
    for (std::size_t i = 0; i < derived.id.size(); ++i) {
      if (derived.traced[i] || edge[i]) continue;
      ++measured;
      wrong += derived.id[i] != truth.id[i];
    }
    const double share =
        measured ? static_cast<double>(wrong) / static_cast<double>(measured) : 0.0;
    std::printf("    frame %d: %zu of %zu measured pixels show another object\n", m,
                wrong, measured);
    v.measured += measured;
    v.wrong += wrong;
    if (share > v.worst_share) {
      v.worst_share = share;
      v.worst_frame = m;
    }
  }
  return v;
}

// No derived frame may show another object than its trace on more than this share of
// the pixels measured: a few pixels along silhouettes that the edge mask's one pixel
// does not cover, never a region.
constexpr double kMaxWrongShare = 0.002;

TEST(Visibility, WalkingThroughAThinWall) {
  const Scene scene = room_with_thin_wall();
  // 1.6 m in 16 frames along +z through the wall at z = 6: frame 8 is 0.1 m past it.
  const CameraPath path =
      straight_walk({0.3, 1.5, 5.2}, {0.3, 1.5, 6.8}, {0, -0.1, 1}, 17);
  for (auto [a, b] : {std::pair{0, 8}, std::pair{4, 12}, std::pair{0, 16}}) {
    const Visibility v = derived_against_traces(scene, path, a, b, 96, 72);
    std::printf("  keyframes %d-%d: worst frame %d, %.2f %% wrong\n", a, b, v.worst_frame,
                100 * v.worst_share);
    EXPECT_LE(v.worst_share, kMaxWrongShare)
        << "keyframes " << a << "-" << b << ": frame " << v.worst_frame
        << " shows another object than its trace";
  }
}

TEST(Visibility, GrazingAWallAFewCentimetresAway) {
  const Scene scene = room_with_thin_wall();
  // Along the room's left wall (x = -3) at 3 cm, looking ahead and slightly into it.
  const CameraPath path =
      straight_walk({-2.97, 1.4, 1.0}, {-2.97, 1.4, 4.0}, {-0.25, -0.05, 1}, 17);
  for (auto [a, b] : {std::pair{0, 8}, std::pair{0, 16}}) {
    const Visibility v = derived_against_traces(scene, path, a, b, 96, 72);
    std::printf("  keyframes %d-%d: worst frame %d, %.2f %% wrong\n", a, b, v.worst_frame,
                100 * v.worst_share);
    EXPECT_LE(v.worst_share, kMaxWrongShare) << "keyframes " << a << "-" << b;
  }
}

TEST(Visibility, ANearObjectLeavingTheView) {
  const Scene scene = room_with_thin_wall();
  // The sphere (centre (0.8, 0.5, 9)) passes 0.6 m from the camera and leaves the view
  // at the bottom left as the camera turns away from it.
  const Imath::V3d up(0, 1, 0);
  const CameraPath path({{0, {1.6, 1.1, 7.6}, {0.9, 0.6, 9.0}, up, 60},
                         {16, {1.4, 1.1, 9.2}, {2.4, 1.0, 11.0}, up, 60}},
                        30.0, "visibility test turn");
  for (auto [a, b] : {std::pair{0, 8}, std::pair{0, 16}}) {
    const Visibility v = derived_against_traces(scene, path, a, b, 96, 72);
    std::printf("  keyframes %d-%d: worst frame %d, %.2f %% wrong\n", a, b, v.worst_frame,
                100 * v.worst_share);
    EXPECT_LE(v.worst_share, kMaxWrongShare) << "keyframes " << a << "-" << b;
  }
}

// The probes themselves, with a stand-in tracer whose answers are known: a wall at
// depth 2 over the left half of the view, the background elsewhere.
struct HalfWall {
  int w;
  void operator()(const Camera&, std::span<const V2d> p, std::span<PrimaryHit> h) const {
    for (std::size_t k = 0; k < p.size(); ++k)
      h[k] = p[k].x < 0.5 * w ? PrimaryHit{7, 2.0f} : PrimaryHit{};
  }
};

Frame frame_of(int w, int h, int wall_columns) {
  Frame f(0, Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60, w, h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < wall_columns; ++x) {
      f.id(x, y) = 7;
      f.depth(x, y) = 2.0f;
    }
  return f;
}

TEST(VisibilityProbes, AFrameThatShowsWhatTheTraceSeesMarksNothing) {
  for (auto [w, h] : {std::pair{33, 17}, std::pair{1, 1}, std::pair{2, 3}}) {
    const Frame f = frame_of(w, h, w / 2);  // the columns whose centres are left of w / 2
    Plane<std::uint8_t> mask(w, h, 0);
    VisibilityProbeStats st;
    probe_visibility(f, HalfWall{w}, {}, mask, &st);
    EXPECT_GT(st.probes, 0u);
    EXPECT_EQ(st.marked, 0u) << w << "x" << h;
  }
}

TEST(VisibilityProbes, AMissingSurfaceIsMarkedOutToTheNextProbes) {
  // The frame shows the wall only on its first 8 columns of 16 it covers: the 8 columns
  // beyond show the background where the trace finds the wall.
  const int w = 64, h = 32;
  const Frame f = frame_of(w, h, 8);
  Plane<std::uint8_t> mask(w, h, 0);
  VisibilityProbeStats st;
  probe_visibility(f, HalfWall{w}, {}, mask, &st);
  EXPECT_GT(st.unseen, 0u);
  for (int y = 0; y < h; ++y) {
    for (int x = 10; x < 32; ++x) ASSERT_EQ(mask(x, y), 1) << x << "," << y;
    for (int x = 40; x < w; ++x) ASSERT_EQ(mask(x, y), 0) << x << "," << y;
  }
  // Probes off: nothing marked.
  Plane<std::uint8_t> none(w, h, 0);
  VisibilityProbeOptions off;
  off.spacing = 0;
  probe_visibility(f, HalfWall{w}, off, none);
  for (std::size_t i = 0; i < none.size(); ++i) ASSERT_EQ(none[i], 0);
}

TEST(VisibilityProbes, AFrameMostlyWrongIsTracedWhole) {
  const int w = 40, h = 30;
  const Frame f = frame_of(w, h, 0);  // all background
  Plane<std::uint8_t> mask(w, h, 0);
  VisibilityProbeOptions o;
  o.whole_frame_share = 0.3f;  // half the probes fail
  probe_visibility(f, HalfWall{w}, o, mask);
  for (std::size_t i = 0; i < mask.size(); ++i) ASSERT_EQ(mask[i], 1);
}

TEST(VisibilityProbes, BadInputIsRefused) {
  const Frame f = frame_of(8, 8, 4);
  Plane<std::uint8_t> wrong(7, 8, 0), mask(8, 8, 0);
  EXPECT_THROW(probe_visibility(f, HalfWall{8}, {}, wrong), Error);
  EXPECT_THROW(probe_visibility(f, PrimaryIntersector{}, {}, mask), Error);
  VisibilityProbeOptions nan;
  nan.depth_tolerance = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(probe_visibility(f, HalfWall{8}, nan, mask), Error);
}

// The segment analysis sees the wall walk too: its middle frame, 9 cm in front of the
// wall, is explained by neither warp (the keyframe in front sees the wall stretched
// past its splats, the one behind sees the room beyond it), so the segment splits,
// though the two warps, each filled from the other, would agree (a share of 0).
TEST(Visibility, TheSegmentAnalysisSplitsAWalkThroughAThinWall) {
  const Scene scene = room_with_thin_wall();
  const CameraPath path =
      straight_walk({0.3, 1.5, 5.2}, {0.3, 1.5, 6.8}, {0, -0.1, 1}, 17);
  const int w = 96, h = 72;
  TraceOptions topt;
  topt.threads = 2;
  topt.light_samples = 8;
  topt.indirect_rays = 0;
  const Tracer tracer(scene, topt);
  // Keyframes 0 and 14: the middle frame 7 is at z = 5.9.
  Frame key_a(0, path.pose(0).camera(w, h)), key_b(14, path.pose(14).camera(w, h));
  tracer.trace(key_a);
  tracer.trace(key_b);
  const Camera m = path.pose(7).camera(w, h), before = path.pose(6).camera(w, h),
               after = path.pose(8).camera(w, h);
  AnimationQualityMetric metric(w, h);
  PlacementOptions o;
  o.warp = retexturing_warp(tracer, o.warp);
  const SegmentAnalysis r =
      analyse_segment({0, 14}, key_a, key_b, m, &before, &after, metric, o);
  std::printf("  middle frame 7: hole share %.3f, above 1 JND %.3f\n", r.hole_share,
              r.share_above_1jnd);
  EXPECT_GT(r.hole_share, o.split_hole_share);
  EXPECT_TRUE(r.split);
}

}  // namespace
}  // namespace wt
