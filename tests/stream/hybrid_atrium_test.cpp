// Issue 6's measure on the built-in atrium: the hybrid frames (before antialiasing)
// against traces of the same cameras. The AQM share of pixels above 1 JND is at most 5 %
// on average, and the mean share of pixels traced per frame is below the paper's 43.9 %.
// Frames 100-199 at 320x240: four initial segments, two of which split (the figures at
// 640x480 over all 200 frames are in the closing note).
#include "engine/run/hybrid_evaluation.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace wt {
namespace {

TEST(HybridAtrium, WithinFivePercentOfTheTraceTracingFewerPixelsThanThePaper) {
  RunOptions options;
  options.scene = "atrium";
  options.width = 320;
  options.height = 240;
  options.frames = FrameSelection::range(100, 199);
  options.threads = 2;
  options.antialiasing = Antialiasing::None;  // the frames before antialiasing
  const HybridEvaluation e = evaluate_hybrid(options);
  ASSERT_EQ(e.frames.size(), 100u);
  std::printf(
      "  %d keyframes of 100; traced per frame %.2f %% (max %.2f %%); above 1 JND vs "
      "trace %.2f %% (derived %.2f %%)\n",
      e.keyframes(), 100 * e.mean_traced_share(), 100 * e.max_traced_share(),
      100 * e.mean_above_1jnd(), 100 * e.mean_above_1jnd_derived());
  // Keyframes are traces (0 by construction) and dilute the first mean, so the derived
  // frames are held to the bound alone too (4.19 % measured since the metric's fixed
  // adapting level, issue 18; 5.08 % before it, when the bound was left unasserted). The
  // criterion against the reference with the defaults users run: hybrid_reference_test.
  EXPECT_LE(e.mean_above_1jnd(), 0.05);
  EXPECT_LE(e.mean_above_1jnd_derived(), 0.05);
  EXPECT_LT(e.mean_traced_share(), 0.439);
  // The hybrid derives most frames (and a derived frame is not a trace in disguise).
  EXPECT_LT(e.keyframes(), 25);
  for (const FrameComparison& f : e.frames) {
    if (f.key) continue;
    EXPECT_LT(f.traced_share, 0.9) << "frame " << f.frame;
  }
}

}  // namespace
}  // namespace wt
