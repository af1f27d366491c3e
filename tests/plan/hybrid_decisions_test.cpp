// The hybrid's recursion on a constructed room (issue 6): it splits where the warps of a
// segment's ends disagree (a sideways pass by a near occluder), not where they agree (a
// slow straight walk, a pure turn, whose holes are only where the view enters at the
// border). Its mirrors are there for the object selection: a mirror whose reflection
// slides as the camera moves is re-traced; one that shows a uniform panel, and any
// diffuse object, are not.
#include "engine/scene/builder.hpp"
#include "engine/scene/camera_path.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/pixel_flow.hpp"
#include "tests/keyframe_cache.hpp"
#include "tests/plan/whole_segment_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace wt {
namespace {

constexpr int kW = 96, kH = 72;

// A room 8 m wide and 8 m deep with a tiled back wall and floor (tiles large enough to
// be resolved at this size), a near pillar, a mirror on the left wall that faces the
// tiled right wall, a mirror on the right wall that faces a uniformly emitting panel, and
// a diffuse box.
struct Room {
  Scene scene;
  std::uint32_t pillar = 0, mirror_tiles = 0, mirror_uniform = 0, box = 0;
};

Room make_room() {
  SceneBuilder b("room");
  Material tiles;
  tiles.diffuse = {0.8f, 0.8f, 0.75f};
  tiles.pattern = Pattern::Tiles;
  tiles.pattern_period = 0.5f;
  tiles.pattern_color = {0.1f, 0.12f, 0.15f};
  const std::uint32_t tiled = b.add_material(tiles);
  Material grey;
  grey.diffuse = {0.5f, 0.45f, 0.4f};
  const std::uint32_t diffuse = b.add_material(grey);
  Material mirror;
  mirror.kind = MaterialClass::Mirror;
  mirror.specular = {0.9f, 0.9f, 0.9f};
  const std::uint32_t reflective = b.add_material(mirror);
  Material panel;
  panel.kind = MaterialClass::Emissive;
  panel.emission = {0.6f, 0.6f, 0.6f};
  const std::uint32_t emitter = b.add_material(panel);
  Room r;
  add_quad(b.add_object("back wall", tiled), {-4, 0, 8}, {4, 0, 8}, {4, 4, 8}, {-4, 4, 8},
           8, 4);
  add_quad(b.add_object("floor", tiled), {-4, 0, -2}, {-4, 0, 8}, {4, 0, 8}, {4, 0, -2},
           8, 8);
  add_quad(b.add_object("right wall", tiled), {4, 0, 8}, {4, 0, -2}, {4, 4, -2},
           {4, 4, 8}, 8, 4);
  // Emitters light their front: wound to face the room (+x).
  add_quad(b.add_object("left panel", emitter), {-4, 0, 8}, {-4, 0, -2}, {-4, 4, -2},
           {-4, 4, 8}, 4, 4);
  // A bright strip on the tiled wall, out of the direct views below: the mirror facing
  // the tiles shows its edge, which slides across the mirror as the camera walks past.
  Material strip;
  strip.kind = MaterialClass::Emissive;
  strip.emission = {1.0f, 1.0f, 1.0f};
  add_quad(b.add_object("lamp strip", b.add_material(strip)), {3.99f, 0.2f, 2.4f},
           {3.99f, 0.2f, 3.4f}, {3.99f, 3.8f, 3.4f}, {3.99f, 3.8f, 2.4f}, 1, 2);  // -x
  add_box(b.add_object("pillar", diffuse), {-0.15f, 0, 1.6f}, {0.15f, 3, 1.9f}, 0.25f);
  r.pillar = static_cast<std::uint32_t>(b.scene().objects.size());
  // Mirror on the left, facing the tiled right wall (normal (1, 0, -1) / sqrt 2): what it
  // shows slides as the camera moves.
  add_quad(b.add_object("mirror facing tiles", reflective), {-2.72f, 1.1f, 4.83f},
           {-2.72f, 1.9f, 4.83f}, {-1.88f, 1.9f, 5.67f}, {-1.88f, 1.1f, 5.67f}, 2, 2);
  r.mirror_tiles = static_cast<std::uint32_t>(b.scene().objects.size());
  // Mirror on the right, facing the uniform emitting panel on the left (normal (-1, 0,
  // -1)), low and short enough that every reflected ray from the paths below meets the
  // panel.
  add_quad(b.add_object("mirror facing the panel", reflective), {1.88f, 1.1f, 5.67f},
           {1.88f, 1.9f, 5.67f}, {2.72f, 1.9f, 4.83f}, {2.72f, 1.1f, 4.83f}, 2, 2);
  r.mirror_uniform = static_cast<std::uint32_t>(b.scene().objects.size());
  add_box(b.add_object("box", tiled), {0.8f, 0, 4.0f}, {1.6f, 0.8f, 4.8f}, 0.2f);
  r.box = static_cast<std::uint32_t>(b.scene().objects.size());
  r.scene = b.finish();
  r.scene.point_lights.push_back({{0, 3.5f, 3}, {6, 6, 6}});

  return r;
}

class HybridDecisions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new Room(make_room());
    TraceOptions t;
    t.indirect_rays = 16;
    tracer_ = new Tracer(room_->scene, t);
  }
  static void TearDownTestSuite() {
    delete tracer_;
    delete room_;
  }
  // The analysis of [0, 24] on a path from (eye0, target0) to (eye1, target1), warped as
  // the stream warps (re-texturing the tiles).
  SegmentPlan plan(Imath::V3d eye0, Imath::V3d target0, Imath::V3d eye1,
                   Imath::V3d target1, PlacementOptions o = {}, int w = kW, int h = kH) {
    walk_ = std::make_unique<Walkthrough>(CameraPath({{0, eye0, target0, {0, 1, 0}, 60},
                                                      {24, eye1, target1, {0, 1, 0}, 60}},
                                                     30, "constructed"),
                                          0, 1);
    keys_.clear();
    w_ = w;
    h_ = h;
    o.warp = retexturing_warp(*tracer_, o.warp);
    AnimationQualityMetric metric(w, h);
    return plan_segment(
        {0, 24}, [&](int f) -> const Frame& { return key(f); },
        [&](int f) { return walk_->camera(f, w_, h_); }, walk_->frame_count(), metric, o);
  }
  const Frame& key(int f) { return keys_.get(f, walk_->camera(f, w_, h_), *tracer_); }
  static bool selected(const SegmentAnalysis& a, std::uint32_t id) {
    return std::find(a.retrace_objects.begin(), a.retrace_objects.end(), id) !=
           a.retrace_objects.end();
  }
  int w_ = kW, h_ = kH;
  static Room* room_;
  static Tracer* tracer_;
  std::unique_ptr<Walkthrough> walk_;
  wt::testing::KeyframeCache keys_;
};
Room* HybridDecisions::room_ = nullptr;
Tracer* HybridDecisions::tracer_ = nullptr;

TEST_F(HybridDecisions, ASidewaysPassByANearOccluderSplits) {
  const SegmentPlan p =
      plan({-1.2, 1.4, 0}, {-1.2, 1.4, 8}, {1.2, 1.4, 0}, {1.2, 1.4, 8});
  ASSERT_FALSE(p.analyses.empty());
  EXPECT_TRUE(p.analyses.front().split)
      << "share above 1 JND " << p.analyses.front().share_above_1jnd;
  EXPECT_GT(p.keyframes.size(), 2u);
}

TEST_F(HybridDecisions, ASlowStraightWalkDoesNotSplit) {
  const SegmentPlan p =
      plan({0.4, 1.4, -1.0}, {0.4, 1.4, 8}, {0.4, 1.4, -0.9}, {0.4, 1.4, 8});
  ASSERT_EQ(p.analyses.size(), 1u)
      << "share above 1 JND " << p.analyses.front().share_above_1jnd;
  EXPECT_FALSE(p.analyses.front().split);
  EXPECT_LT(p.analyses.front().share_above_1jnd, PlacementOptions{}.split_share);
}

TEST_F(HybridDecisions, APureTurnWarpsExactlyAndItsHolesAreAtTheBorder) {
  const Imath::V3d eye{0.4, 1.4, -1.0};
  const SegmentPlan p =
      plan(eye, {-1.5, 1.4, 8}, eye, {1.5, 1.4, 8});  // about 21 degrees
  ASSERT_EQ(p.analyses.size(), 1u)
      << "share above 1 JND " << p.analyses.front().share_above_1jnd;
  EXPECT_FALSE(p.analyses.front().split);
  // A derived frame of the turn: every hole lies where the view enters at the image's
  // left or right border (what neither keyframe saw), none inside. (The pixels where
  // two objects meet, traced by default, are not holes: left to the warps here.)
  DeriveOptions holes_only;
  holes_only.trace_edges = false;
  for (int f : {6, 12, 18}) {
    DeriveStats ds;
    const Frame d = derive_frame(f, walk_->camera(f, kW, kH), key(0), key(24), *tracer_,
                                 holes_only, &ds);
    Frame traced(f, walk_->camera(f, kW, kH));
    tracer_->trace(traced);
    int inner_holes = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 2; x < kW - 2; ++x) inner_holes += (d.traced(x, y) != 0) ? 1 : 0;
    EXPECT_EQ(inner_holes, 0) << "frame " << f << ": " << ds.holes << " holes";
  }
}

TEST_F(HybridDecisions,
       AMirrorWhoseReflectionSlidesIsReTracedAndOneShowingAUniformPanelIsNot) {
  // A 1 m sideways walk looking at both mirrors: in the left one the tiled right wall
  // slides by (reflections do not move with the mirror's surface, so the two warps
  // disagree there); the right one shows the uniform panel from every point of the walk.
  // Neither diffuse object nor the tiled walls (diffuse) may be selected.
  const SegmentPlan p = plan({-0.45, 1.5, 0.2}, {-0.45, 1.5, 8}, {0.45, 1.5, 0.2},
                             {0.45, 1.5, 8}, {}, 160, 120);
  ASSERT_FALSE(p.analyses.empty());
  const SegmentAnalysis& a = p.analyses.front();
  ASSERT_TRUE(a.specular_analysis);
  EXPECT_TRUE(selected(a, room_->mirror_tiles));
  EXPECT_FALSE(selected(a, room_->mirror_uniform));
  for (std::uint32_t id : a.retrace_objects)
    EXPECT_TRUE(id == room_->mirror_tiles || id == room_->mirror_uniform)
        << "object " << id;
  // Every derived frame of the segment then traces the selected mirror's pixels.
  for (const SegmentAnalysis& leaf : p.leaves)
    if (leaf.segment.b - leaf.segment.a >= 2) {
      EXPECT_TRUE(selected(leaf, room_->mirror_tiles))
          << "segment " << leaf.segment.a << "-" << leaf.segment.b;
    }
}

}  // namespace
}  // namespace wt
