// The depth-first segment recursion: leaves in frame order, the same plan as a whole
// recursion, and never more keyframes held than budgets/ plans for.
#include "engine/plan/segment_recursion.hpp"
#include "budgets/memory_plan.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "engine/stream/frame_source.hpp"
#include "tests/keyframe_cache.hpp"
#include "tests/plan/whole_segment_plan.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>

namespace wt {
namespace {

constexpr int kW = 48, kH = 36;

class SegmentRecursionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = make_cornell_box();
    TraceOptions t;
    t.threads = 2;
    t.indirect_rays = 8;
    tracer_ = std::make_unique<Tracer>(scene_, t);
    walk_ = std::make_unique<Walkthrough>(cornell_path(), 0, 1);
    metric_ = std::make_unique<AnimationQualityMetric>(kW, kH);
  }
  const Frame& key(int f) { return keys_.get(f, walk_->camera(f, kW, kH), *tracer_); }
  // A held keyframe: its planes and the shading every warp of it carries.
  std::int64_t held_keyframe_bytes() const {
    return static_cast<std::int64_t>(
        keyframe_bytes(kW, kH, scene_.has_mirrors_or_glass()));
  }
  // What a hybrid source holds besides its keyframes: deriving, and the metric and the
  // analysis beyond the warps' scratch they take turns with.
  static std::int64_t source_working_set_bytes() {
    return static_cast<std::int64_t>(derive_working_set_bytes(kW, kH) +
                                     analysis_beyond_derive_bytes(kW, kH, 2));
  }
  Scene scene_;
  std::unique_ptr<Tracer> tracer_;
  std::unique_ptr<Walkthrough> walk_;
  std::unique_ptr<AnimationQualityMetric> metric_;
  wt::testing::KeyframeCache keys_;
};

TEST_F(SegmentRecursionTest, LeavesComeInFrameOrderWithBoundedPendingKeyframes) {
  PlacementOptions o;
  o.split_share = -1;  // split wherever a segment can be split: the deepest recursion
  const Segment initial{0, 25};
  SegmentRecursion r(
      initial, [&](int f) -> const Frame& { return key(f); },
      [&](int f) { return walk_->camera(f, kW, kH); }, walk_->frame_count(),
      metric_.get(), o);
  int next_a = 0, leaves = 0;
  std::size_t most_pending = 0;
  std::vector<SegmentAnalysis> analyses;
  while (auto leaf = r.next_leaf(&analyses)) {
    EXPECT_EQ(leaf->segment.a, next_a);  // contiguous, in order
    EXPECT_LE(leaf->segment.b - leaf->segment.a, 2);
    next_a = leaf->segment.b;
    ++leaves;
    // Held now: this leaf's ends and the pending segments' ends.
    std::vector<int> held = r.pending_keyframes();
    held.push_back(leaf->segment.a);
    held.push_back(leaf->segment.b);
    std::sort(held.begin(), held.end());
    held.erase(std::unique(held.begin(), held.end()), held.end());
    most_pending = std::max(most_pending, held.size());
  }
  EXPECT_EQ(next_a, 25);
  // 25 = 12 + 13, 12 = 6 + 6, 13 = 6 + 7, 6 = 3 + 3, 7 = 3 + 4, 3 = 1 + 2, 4 = 2 + 2:
  // 16 leaves (9 of length 2, 7 of length 1); 15 splits and the 9 length-2 segments
  // are analysed (their middle frame is derived), those of length 1 are not.
  EXPECT_EQ(leaves, 16);
  EXPECT_EQ(analyses.size(), 24u);
  EXPECT_LE(static_cast<int>(most_pending), keyframes_pending(25));
  EXPECT_GE(static_cast<int>(most_pending),
            keyframes_pending(25) - 1);  // the bound is tight

  // The whole-segment plan is the same recursion.
  const SegmentPlan plan = plan_segment(
      initial, [&](int f) -> const Frame& { return key(f); },
      [&](int f) { return walk_->camera(f, kW, kH); }, walk_->frame_count(), *metric_, o);
  EXPECT_EQ(plan.leaves.size(), 16u);
  EXPECT_EQ(plan.keyframes.size(), 17u);
  EXPECT_EQ(plan.analyses.size(), analyses.size());
}

// The analyses borrow the derive workspace's two warps in a run (FrameSource): with a
// borrowed pair, which derived frames scribble over between analyses, every decision is
// the one the analyses make with warps of their own.
TEST_F(SegmentRecursionTest, ABorrowedWarpPairChangesNoDecision) {
  PlacementOptions o;
  o.split_share = -1;  // every analysis splits: 24 of them
  const Segment initial{0, 25};
  auto run = [&](WarpPair* warps) {
    SegmentRecursion r(
        initial, [&](int f) -> const Frame& { return key(f); },
        [&](int f) { return walk_->camera(f, kW, kH); }, walk_->frame_count(),
        metric_.get(), o, warps);
    std::vector<SegmentAnalysis> analyses;
    while (r.next_leaf(&analyses)) {
      if (!warps) continue;
      // What a derived frame leaves in the pair: other values everywhere.
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (WarpedImage* w : {&warps->from_a, &warps->from_b}) {
        w->color.fill(V3f(nan, nan, nan));
        w->depth.fill(-1.0f);
        w->id.fill(7u);
        w->covered.fill(1);
      }
    }
    return analyses;
  };
  const std::vector<SegmentAnalysis> own = run(nullptr);
  WarpPair pair;
  const std::vector<SegmentAnalysis> borrowed = run(&pair);
  ASSERT_EQ(own.size(), 24u);
  ASSERT_EQ(borrowed.size(), own.size());
  for (std::size_t i = 0; i < own.size(); ++i) {
    EXPECT_EQ(borrowed[i].segment.a, own[i].segment.a);
    EXPECT_EQ(borrowed[i].segment.b, own[i].segment.b);
    EXPECT_EQ(borrowed[i].share_above_1jnd, own[i].share_above_1jnd) << i;
    EXPECT_EQ(borrowed[i].share_above_1jnd_unmasked, own[i].share_above_1jnd_unmasked);
    EXPECT_EQ(borrowed[i].max_probability, own[i].max_probability);
    EXPECT_EQ(borrowed[i].hole_share, own[i].hole_share);
    EXPECT_EQ(borrowed[i].retrace_objects, own[i].retrace_objects);
    EXPECT_EQ(borrowed[i].split, own[i].split);
  }
  EXPECT_EQ(pair.from_a.color.width(), kW);  // the analyses warped into the pair
}

TEST_F(SegmentRecursionTest,
       TheExpectedShareChangesNoDecisionAndHalvesTheWarpsDifference) {
  // The planner's estimate of its derived frames' error: a second comparison, the
  // blend-to-be (half way between the warps) against a warp. Asked for or not, the
  // decisions are the same; the estimate lies below what the warps' whole difference
  // shows, and below it strictly where that difference is visible.
  PlacementOptions o;
  o.split_share = -1;  // every analysis splits: 24 of them
  const Segment initial{0, 25};
  auto run = [&](bool expected) {
    o.expected_share = expected;
    SegmentRecursion r(
        initial, [&](int f) -> const Frame& { return key(f); },
        [&](int f) { return walk_->camera(f, kW, kH); }, walk_->frame_count(),
        metric_.get(), o);
    std::vector<SegmentAnalysis> analyses;
    while (r.next_leaf(&analyses)) {
    }
    return analyses;
  };
  const std::vector<SegmentAnalysis> plain = run(false), with = run(true);
  ASSERT_EQ(plain.size(), 24u);
  ASSERT_EQ(with.size(), plain.size());
  int visible = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].expected_share_above_1jnd, -1.0);
    EXPECT_EQ(with[i].share_above_1jnd, plain[i].share_above_1jnd) << i;
    EXPECT_EQ(with[i].retrace_objects, plain[i].retrace_objects);
    EXPECT_EQ(with[i].split, plain[i].split);
    const double e = with[i].expected_share_above_1jnd;
    EXPECT_GE(e, 0.0) << i;
    EXPECT_LE(e, with[i].share_above_1jnd_unmasked) << i;
    if (with[i].share_above_1jnd_unmasked > 0.01) {
      ++visible;
      EXPECT_LT(e, with[i].share_above_1jnd_unmasked) << i;
    }
  }
  EXPECT_GT(visible, 0);  // the walk has segments whose warps differ visibly
}

TEST_F(SegmentRecursionTest, TheHybridSourceHoldsNoMoreKeyframesThanPlanned) {
  PlacementOptions o;
  o.split_share = -1;
  MemoryAccount account;
  FrameSource source(RenderMode::Hybrid, *walk_, *tracer_, kW, kH, 25, o,
                     ViewingConditions{}, &account);
  Frame out;
  FrameStats st;
  int keys = 0;
  for (int f = 0; f < walk_->frame_count(); ++f) {
    source.render(f, out, st);
    keys += st.key ? 1 : 0;
    EXPECT_EQ(out.index, f);
  }
  EXPECT_GT(keys, walk_->frame_count() /
                      2);  // split everywhere: every other frame is a keyframe
  RunShape shape;
  shape.keyframes = shape.recursion = true;
  const std::int64_t frame = held_keyframe_bytes();
  const std::int64_t fixed = source_working_set_bytes();
  const int held = plan_memory(shape).keyframes_held;
  EXPECT_LE(account.peak(), fixed + held * frame);
  EXPECT_GT(account.peak(), fixed + 2 * frame);
}

// A budget that holds fewer keyframes than the deepest recursion needs: the pending
// keyframes furthest ahead give up their place and are traced again when they come (at
// two, none is traced ahead). The frames are the same as with every keyframe held, and
// the peak is that of the fewer.
TEST_F(SegmentRecursionTest, AHybridSourceOfFewerPlacesTracesAgainTheSameFrames) {
  PlacementOptions o;
  o.split_share = -1;  // the deepest recursion: 6 keyframes pending at once
  MemoryAccount all_account;
  FrameSource all(RenderMode::Hybrid, *walk_, *tracer_, kW, kH, 25, o,
                  ViewingConditions{}, &all_account);
  std::vector<Frame> frames(static_cast<std::size_t>(walk_->frame_count()));
  std::vector<FrameStats> stats(frames.size());
  for (int f = 0; f < walk_->frame_count(); ++f)
    all.render(f, frames[static_cast<std::size_t>(f)],
               stats[static_cast<std::size_t>(f)]);
  EXPECT_EQ(all.keyframes_traced_again(), 0);
  const std::int64_t key = held_keyframe_bytes();
  const std::int64_t fixed = source_working_set_bytes();
  EXPECT_GT(all_account.peak(), fixed + kKeyframesTracingAhead * key);
  for (const int places : {kKeyframesTracingAhead, kMinKeyframesHeld}) {
    MemoryAccount few_account;
    FrameSource few(RenderMode::Hybrid, *walk_, *tracer_, kW, kH, 25, o,
                    ViewingConditions{}, &few_account);
    few.set_keyframe_capacity(places);
    Frame b;
    FrameStats sb;
    for (int f = 0; f < walk_->frame_count(); ++f) {
      few.render(f, b, sb);
      const Frame& a = frames[static_cast<std::size_t>(f)];
      ASSERT_EQ(stats[static_cast<std::size_t>(f)].key, sb.key) << f;
      ASSERT_EQ(a.color.size(), b.color.size());
      for (std::size_t i = 0; i < a.color.size(); ++i) {
        ASSERT_EQ(a.color.data()[i], b.color.data()[i])
            << places << " places, frame " << f << " pixel " << i;
        ASSERT_EQ(a.id.data()[i], b.id.data()[i])
            << places << " places, frame " << f << " pixel " << i;
      }
    }
    EXPECT_GT(few.keyframes_traced_again(), 0) << places;
    EXPECT_LE(few_account.peak(), fixed + places * key) << places;
  }
}

// A range or a chunk ends before the walkthrough: the source traces the keyframes its
// frames need and none ahead past the last (frames 0-30 need 0, 25 and 50; without the
// bound the keyframe after 50 is traced ahead too, for nothing).
TEST_F(SegmentRecursionTest, ARangeTracesNoKeyframePastItsLastFrame) {
  for (const RenderMode mode : {RenderMode::Fixed, RenderMode::Hybrid}) {
    PlacementOptions o;
    o.split_share = 2;  // no split: the initial keyframes only
    o.split_hole_share = 2;
    FrameSource bounded(mode, *walk_, *tracer_, kW, kH, 25, o);
    FrameSource unbounded(mode, *walk_, *tracer_, kW, kH, 25, o);
    bounded.set_last_frame(30);
    Frame a, b;
    FrameStats sa, sb;
    for (int f = 0; f <= 30; ++f) {
      bounded.render(f, a, sa);
      unbounded.render(f, b, sb);
      for (std::size_t i = 0; i < a.color.size(); ++i)
        ASSERT_EQ(a.color.data()[i], b.color.data()[i]) << "frame " << f;
    }
    ASSERT_GT(walk_->frame_count(), 51);
    EXPECT_EQ(bounded.keyframes_traced(), 3) << mode_name(mode);
    EXPECT_EQ(unbounded.keyframes_traced(), 4) << mode_name(mode);
  }
}

}  // namespace
}  // namespace wt
