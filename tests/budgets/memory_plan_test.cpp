// The memory plan: byte sizes as people write them, the recursion's keyframe depth, and
// the refusal of a budget below the minimum.
#include "budgets/memory_plan.hpp"
#include "budgets/byte_size.hpp"
#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace wt {
namespace {

TEST(ByteSize, ParsesBinaryUnitsAndPlainBytes) {
  EXPECT_EQ(parse_byte_size("256M", "--memory"), 256 << 20);
  EXPECT_EQ(parse_byte_size("256MiB", "--memory"), 256 << 20);
  EXPECT_EQ(parse_byte_size("1.5G", "--memory"), std::int64_t{3} << 29);
  EXPECT_EQ(parse_byte_size("800k", "--memory"), 800 << 10);
  EXPECT_EQ(parse_byte_size("123456789", "--memory"), 123456789);
}

TEST(ByteSize, RefusesWhatIsNotASize) {
  for (const char* bad :
       {"", "M", "-1M", "0", "12X", "1e300G", "nan", "inf", "1MM", "256 M"}) {
    try {
      parse_byte_size(bad, "--memory");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--memory"), std::string::npos) << e.what();
    }
  }
}

TEST(MemoryPlan, KeyframesPendingFollowTheRecursionDepth) {
  // 25 -> 13 -> 7 -> 4 -> 2: four levels of splits, plus the current segment's two ends.
  EXPECT_EQ(keyframes_pending(25), 6);
  EXPECT_EQ(keyframes_pending(2), 2);
  EXPECT_EQ(keyframes_pending(3), 3);
  EXPECT_EQ(keyframes_pending(1), 2);
  EXPECT_EQ(keyframes_pending(1000), 2 + 9);
}

TEST(MemoryPlan, PoolHoldsTheWindowAndOneFrameAtEachEnd) {
  RunShape s;
  s.frame_bytes = 1000;
  s.halo = 4;
  const MemoryPlan p = plan_memory(s);
  EXPECT_EQ(p.window_frames, 9);
  EXPECT_EQ(p.pool_frames, 11);
  EXPECT_EQ(p.keyframes_held, 0);
  EXPECT_EQ(p.total(), kProgramBaselineBytes + 11 * 1000);
  s.keyframes = s.recursion = true;
  s.key_every = 25;
  EXPECT_EQ(plan_memory(s).keyframes_held, 7);  // six pending, one traced ahead
}

// A budget below what every pending keyframe needs holds as many as fit, down to the
// two ends of a segment and one traced ahead; below that the stages' slack goes (one
// frame besides the window, one output job, the metric on one thread), then the one
// traced ahead: the minimum, which is refused below it.
TEST(MemoryPlan, ABudgetHoldsFewerKeyframesDownToTheMinimum) {
  RunShape s;
  s.frame_bytes = 1000;
  s.keyframe_bytes = 3000;
  s.keyframes = s.recursion = true;
  s.key_every = 25;
  s.analysis_bytes = 5000;
  s.metric_thread_bytes = 2000;  // what the metric's second thread holds
  const MemoryPlan all = plan_memory(s);
  EXPECT_EQ(all.keyframes_held, 7);
  EXPECT_EQ(all.metric_threads, 2);
  EXPECT_EQ(all.keyframes_wanted, 7);
  EXPECT_EQ(plan_memory(s, all.total()).keyframes_held, 7);
  const MemoryPlan five = plan_memory(s, all.total() - 2 * 3000);
  EXPECT_EQ(five.keyframes_held, 5);
  EXPECT_EQ(five.keyframes_wanted, 7);
  EXPECT_EQ(five.total(), all.total() - 2 * 3000);
  EXPECT_NE(five.describe().find("5 of the 7"), std::string::npos) << five.describe();
  EXPECT_EQ(plan_memory(s, all.total() - 2 * 3000 - 1).keyframes_held, 4);
  const MemoryPlan three = plan_memory(s, all.total() - 4 * 3000);
  EXPECT_EQ(three.keyframes_held, kKeyframesTracingAhead);
  EXPECT_EQ(three.pool_frames, 3);  // the window of 1, one rendered, one written
  EXPECT_EQ(three.metric_threads, 2);
  // Below that: the least pool (one frame besides the window), one job, the metric on
  // one thread, still one keyframe traced ahead.
  const MemoryPlan slackless = plan_memory(s, three.total() - 1);
  EXPECT_EQ(slackless.keyframes_held, kKeyframesTracingAhead);
  EXPECT_EQ(slackless.pool_frames, 2);
  EXPECT_EQ(slackless.output_jobs, 1);
  EXPECT_EQ(slackless.metric_threads, 1);
  EXPECT_EQ(slackless.total(), three.total() - 1000 - 2000);
  // Then none traced ahead: the minimum.
  const MemoryPlan least = minimum_memory(s);
  EXPECT_EQ(least.keyframes_held, kMinKeyframesHeld);
  EXPECT_EQ(least.pool_frames, 2);
  EXPECT_EQ(least.output_jobs, 1);
  EXPECT_EQ(least.metric_threads, 1);
  EXPECT_EQ(least.total(), slackless.total() - 3000);
  EXPECT_NE(least.describe().find("none traced ahead"), std::string::npos)
      << least.describe();
  EXPECT_EQ(plan_memory(s, slackless.total()).total(), slackless.total());
  EXPECT_EQ(plan_memory(s, slackless.total() - 1).total(), least.total());
  const MemoryPlan short_of_it = plan_memory(s, least.total() - 1);
  EXPECT_EQ(short_of_it.keyframes_held, kMinKeyframesHeld);
  EXPECT_EQ(short_of_it.total(), least.total());
  EXPECT_THROW(require_budget(short_of_it, least.total() - 1), Error);
  EXPECT_NO_THROW(require_budget(plan_memory(s, least.total()), least.total()));
  // Fixed keyframes: a segment's two ends and one ahead, two at the least; trace mode
  // none.
  s.recursion = false;
  EXPECT_EQ(plan_memory(s).keyframes_held, 3);
  EXPECT_EQ(plan_memory(s, 1).keyframes_held, 2);
  s.keyframes = false;
  EXPECT_EQ(minimum_memory(s).keyframes_held, 0);
}

// The hits of a keyframe's mirror and glass rays while it is traced: one keyframe's, not
// every held one's, and only where there are keyframes.
TEST(MemoryPlan, AKeyframesTraceIsCountedOnce) {
  RunShape s;
  s.frame_bytes = 1000;
  s.keyframe_bytes = 3000;
  s.keyframe_trace_bytes = 500;  // (no halo: a pool of 3 frames)
  EXPECT_EQ(plan_memory(s).total(), kProgramBaselineBytes + 3 * 1000);  // trace mode
  s.keyframes = s.recursion = true;
  const MemoryPlan p = plan_memory(s);
  EXPECT_EQ(p.total(), kProgramBaselineBytes + 3 * 1000 + 7 * 3000 + 500);
  EXPECT_NE(p.describe().find("tracing a keyframe"), std::string::npos) << p.describe();
}

// The lighting's set-up buffers are freed before the first frame's exist: the peak is
// what is always held plus the larger of the two phases, not their sum.
TEST(MemoryPlan, TheSetUpAndTheFramesShareTheirBytes) {
  RunShape s;
  s.frame_bytes = 1000;
  s.halo = 1;  // a pool of 5 frames: 5000 bytes once frames are rendered
  s.lighting_bytes = 300;
  for (const std::int64_t setup :
       {std::int64_t{300}, std::int64_t{2300}, std::int64_t{9300}}) {
    s.lighting_setup_bytes = setup;
    const MemoryPlan p = plan_memory(s);
    const std::int64_t extra = setup - 300;  // what only the set-up holds
    EXPECT_EQ(p.total(),
              kProgramBaselineBytes + 300 + std::max<std::int64_t>(extra, 5000))
        << setup;
    const bool listed = p.describe().find("set-up only") != std::string::npos;
    EXPECT_EQ(listed, extra > 0) << p.describe();
  }
}

TEST(MemoryPlan, BudgetBelowTheMinimumIsRefusedNamingIt) {
  RunShape s;
  s.frame_bytes = 1 << 20;
  s.halo = 1;
  s.filter_bytes = 12345;
  const MemoryPlan p = plan_memory(s);
  EXPECT_NO_THROW(require_budget(p, p.total()));
  try {
    require_budget(p, p.total() - 1);
    ADD_FAILURE() << "a budget one byte short was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(p.total()) + " bytes"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("frame pool"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wt
