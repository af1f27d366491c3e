// The hybrid's decisions: which objects are re-traced, when a segment splits, and what a
// camera at rest skips.
#include "engine/scene/builtin_scenes.hpp"
#include "engine/trace/tracer.hpp"
#include "tests/keyframe_cache.hpp"
#include "tests/plan/whole_segment_plan.hpp"

#include <gtest/gtest.h>

#include <map>

namespace wt {
namespace {

constexpr auto kMirror = static_cast<std::uint8_t>(MaterialClass::Mirror);
constexpr auto kDiffuse = static_cast<std::uint8_t>(MaterialClass::Diffuse);

struct Maps {
  Plane<float> p{40, 30, 0.0f};
  Plane<std::uint32_t> id{40, 30, 0u};
  Plane<std::uint8_t> material{40, 30, kDiffuse};
  Plane<std::uint8_t> ignore{40, 30, 0};
};

// A w x h block of object `obj` with probability `prob` at (x0, y0).
void block(Maps& m, int x0, int y0, int w, int h, std::uint32_t obj, std::uint8_t cls,
           float prob) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      m.id(x, y) = obj;
      m.material(x, y) = cls;
      m.p(x, y) = prob;
    }
}

TEST(SelectObjects, AGroupOfMinGroupPixelsAboveTwoJndSelectsAViewDependentObject) {
  PlacementOptions o;
  Maps m;
  block(m, 0, 0, 40, 30, 7, kMirror, 0.0f);  // a large mirror, mostly invisible error
  block(m, 5, 5, 4, 4, 7, kMirror, 0.95f);   // 16 pixels above 2 JND, 8-connected
  EXPECT_EQ(select_objects(m.p, m.id, m.material, m.ignore, o),
            (std::vector<std::uint32_t>{7}));
  block(m, 5, 5, 4, 4, 7, kMirror, 0.0f);
  block(m, 5, 5, 5, 3, 7, kMirror, 0.95f);  // 15 pixels: not enough
  EXPECT_TRUE(select_objects(m.p, m.id, m.material, m.ignore, o).empty());
  // Diagonal neighbours join a group (8-connectivity): 15 + 1 touching at a corner.
  m.p(10, 8) = 0.95f;
  EXPECT_EQ(select_objects(m.p, m.id, m.material, m.ignore, o),
            (std::vector<std::uint32_t>{7}));
}

TEST(SelectObjects, MoreThanObjectShareAboveOneJndSelects) {
  PlacementOptions o;
  Maps m;
  block(m, 0, 0, 10, 10, 3, kMirror, 0.0f);
  for (int x = 0; x < 10; ++x)
    m.p(x, 0) = m.p(x, 2) = m.p(x, 4) = 0.8f;  // 30 %, in thin rows
  for (int x = 0; x < 10; x += 2) m.p(x, 0) = 0.8f;
  EXPECT_EQ(select_objects(m.p, m.id, m.material, m.ignore, o),
            (std::vector<std::uint32_t>{3}));
  o.object_share = 0.35;
  EXPECT_TRUE(select_objects(m.p, m.id, m.material, m.ignore, o).empty());
}

TEST(SelectObjects, DiffuseObjectsAreNeverSelectedAndMaskedPixelsDoNotCount) {
  PlacementOptions o;
  Maps m;
  block(m, 0, 0, 20, 20, 2, kDiffuse, 1.0f);
  block(m, 20, 0, 20, 20, 5, kMirror, 0.0f);
  // The masked rows of the mirror (e.g. holes) are above 2 JND: they do not count.
  for (int y = 0; y < 8; ++y)
    for (int x = 20; x < 40; ++x) {
      m.p(x, y) = 1.0f;
      m.ignore(x, y) = 1;
    }
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) m.ignore(x, y) = 1;  // the diffuse object all masked
  EXPECT_TRUE(select_objects(m.p, m.id, m.material, m.ignore, o).empty());
}

TEST(SelectObjects, AnObjectMostlyMaskedFromTheMetricIsReTraced) {
  // A view-dependent object whose pixels are mostly holes or their margin (a glossy
  // torus the camera nears: the keyframes' pixels splatted apart, the holes between
  // them traced with the highlight where the frame's eye sees it): the metric cannot
  // judge what the warps show of it.
  PlacementOptions o;
  Maps m;
  block(m, 0, 0, 20, 10, 9, kMirror, 0.0f);  // 200 pixels, no visible difference
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 20; ++x) m.ignore(x, y) = 1;  // half masked: still judged
  EXPECT_TRUE(select_objects(m.p, m.id, m.material, m.ignore, o).empty());
  m.ignore(0, 5) = 1;  // one more: more than half
  EXPECT_EQ(select_objects(m.p, m.id, m.material, m.ignore, o),
            (std::vector<std::uint32_t>{9}));
  o.unjudged_share = 0.6;
  EXPECT_TRUE(select_objects(m.p, m.id, m.material, m.ignore, o).empty());
  o.unjudged_share = 0.5;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) m.ignore(x, y) = 1;  // all of it masked
  EXPECT_EQ(select_objects(m.p, m.id, m.material, m.ignore, o),
            (std::vector<std::uint32_t>{9}));
}

class CornellPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = make_cornell_box();
    tracer_ = std::make_unique<Tracer>(scene_, TraceOptions{});
    walk_ = std::make_unique<Walkthrough>(cornell_path(), 0, 1);
    metric_ = std::make_unique<AnimationQualityMetric>(64, 48);
  }
  const Frame& key(int f) { return keys_.get(f, camera(f), *tracer_); }
  Camera camera(int f) const { return walk_->camera(f, 64, 48); }
  SegmentPlan plan(const Segment& s, const PlacementOptions& o) {
    return plan_segment(
        s, [&](int f) -> const Frame& { return key(f); },
        [&](int f) { return camera(f); }, walk_->frame_count(), *metric_, o);
  }
  Scene scene_;
  std::unique_ptr<Tracer> tracer_;
  std::unique_ptr<Walkthrough> walk_;
  std::unique_ptr<AnimationQualityMetric> metric_;
  wt::testing::KeyframeCache keys_;
};

TEST_F(CornellPlan, SplitShareDecidesTheRecursion) {
  PlacementOptions never;
  never.split_share = 1.0;
  const SegmentPlan one = plan({0, 25}, never);
  ASSERT_EQ(one.leaves.size(), 1u);
  EXPECT_EQ(one.keyframes, (std::vector<int>{0, 25}));
  EXPECT_FALSE(one.analyses.front().specular_analysis)
      << "the Cornell box has no view-dependent material";
  EXPECT_TRUE(one.analyses.front().retrace_objects.empty());
  PlacementOptions always;
  always.split_share = -1.0;  // any share splits: down to segments of length 2
  const SegmentPlan all = plan({0, 25}, always);
  // The leaves tile 0-25 end to end, none longer than 2: at least 13 of them (a loop
  // over no leaves would assert nothing).
  ASSERT_GE(all.leaves.size(), 13u);
  EXPECT_EQ(all.leaves.front().segment.a, 0);
  EXPECT_EQ(all.leaves.back().segment.b, 25);
  for (std::size_t i = 0; i < all.leaves.size(); ++i) {
    EXPECT_LE(all.leaves[i].segment.b - all.leaves[i].segment.a, 2) << i;
    if (i > 0) {
      EXPECT_EQ(all.leaves[i].segment.a, all.leaves[i - 1].segment.b) << i;
    }
  }
  EXPECT_EQ(all.leaf_of(13).segment.a <= 13, true);
  // Leaves tile the segment in order.
  int at = 0;
  for (const SegmentAnalysis& leaf : all.leaves) {
    EXPECT_EQ(leaf.segment.a, at);
    at = leaf.segment.b;
  }
  EXPECT_EQ(at, 25);
}

TEST_F(CornellPlan, ACameraAtRestSkipsTheWarpAndTheMetric) {
  // A path that holds still: every frame is the keyframe.
  std::vector<PathKey> keys = {
      {0, {0.278, 0.273, -0.8}, {0.278, 0.273, 0}, {0, 1, 0}, 39.3},
      {30, {0.278, 0.273, -0.8}, {0.278, 0.273, 0}, {0, 1, 0}, 39.3}};
  walk_ = std::make_unique<Walkthrough>(CameraPath(keys, 30, "rest"), 0, 1);
  const SegmentPlan p = plan({0, 25}, PlacementOptions{});
  ASSERT_EQ(p.leaves.size(), 1u);
  EXPECT_TRUE(p.leaves.front().camera_at_rest);
  EXPECT_FALSE(p.leaves.front().split);
  EXPECT_EQ(p.leaves.front().aqm_seconds, 0.0);
}

}  // namespace
}  // namespace wt
