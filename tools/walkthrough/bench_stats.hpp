#pragma once
// What a mode's `render --stats` lines say about it: the share of pixels traced and the
// time of each stage, for `walkthrough bench`.
#include <string>
#include <vector>

namespace wt {

struct StageFigures {
  int frames = 0, keyframes = 0;
  double traced_share = 0;  // mean over the frames
  // Mean seconds per frame of each stage as the stats report it (key "seconds").
  double trace = 0, warp = 0, blend = 0, filter = 0, aqm = 0, output = 0;
  double trace_per_keyframe = 0;  // trace seconds of the key frames / their number
  double trace_per_derived = 0;   // holes and re-traced objects in derived frames
};

// The planner's estimate against what came of it, per derived segment (a leaf of the
// recursion): its middle frame's predicted share above 1 JND between the two warps
// (the stats' segment.share_above_1jnd) and the mean share above 1 JND of its derived
// frames against the reference.
struct SegmentOutcome {
  int a = 0, b = 0, frames = 0;
  double predicted = 0, actual = 0;
  // The analysis' estimate of its derived frames' share (the stats'
  // segment.expected_share_above_1jnd); -1: not in the stats.
  double expected = -1;
  // The one-sample trace's mean share over the same frames (-1: no trace in the bench).
  // The estimate judges what the warps add to it: counted as the trace's, the holes
  // and re-traced objects add nothing, and what every one-sample frame gets wrong (a
  // soft shadow's edge inside a pixel, a highlight between samples) no comparison of
  // two one-sample warps can see.
  double trace = -1;
  double added() const { return trace >= 0 ? actual - trace : -1; }
};
struct PlannerAgreement {
  std::vector<SegmentOutcome> segments;
  double correlation = 0;           // Pearson's, over the segments (0 with fewer than 3)
  double expected_correlation = 0;  // the same for the estimate (0: fewer than 3 have it)
  // The estimate's correlation with what the derived frames add to the trace's share.
  double added_correlation = 0;
};
// stats: a hybrid mode's stats file; shares[i]: frame first + i against the reference.
// trace_shares (may be null): the one-sample trace's, frame for frame.
PlannerAgreement planner_agreement(const std::string& stats, int first,
                                   const std::vector<double>& shares,
                                   const std::vector<double>* trace_shares = nullptr);

// Reads path (one JSON object per line and frame). Throws wt::Error naming the file and
// line when a line is not such an object or lacks frame, kind, traced_share or seconds,
// and when the file does not have expected_frames lines.
StageFigures read_stage_figures(const std::string& path, int expected_frames);

}  // namespace wt
