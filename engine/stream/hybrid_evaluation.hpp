#pragma once
// The hybrid against ray tracing every frame (issue 6's measure): the hybrid source renders
// a run of frames (before the antialiasing filter), then each frame is traced with the same
// camera and the AQM compares the two at the traced frame's velocities. The two passes run
// one after the other, so that their wall times can be compared.
#include "engine/stream/frame_source.hpp"

#include <vector>

namespace wt {

struct FrameComparison {
  int frame = 0;
  bool key = false;
  double traced_share = 0, hole_share = 0, object_share = 0;  // of the hybrid frame's pixels
  double above_1jnd = 0;  // AQM share of pixels with P >= 0.75, hybrid vs trace
};

struct HybridEvaluation {
  std::vector<FrameComparison> frames;
  double hybrid_seconds = 0;  // the hybrid pass, its keyframe stage's thread included
  double trace_seconds = 0;   // tracing every frame (the metric's time not counted)
  int keyframes() const;
  double mean_traced_share() const;
  double max_traced_share() const;
  double mean_above_1jnd() const;
  double mean_above_1jnd_derived() const;  // over the derived frames only (0 if none)
};

// Frames first..last of `walk` at width x height; the metric runs with `viewing` and
// `threads` (1 or 2).
HybridEvaluation evaluate_hybrid(const Walkthrough& walk, const Tracer& tracer, int width, int height, int first, int last,
                                 int key_every, const PlanOptions& plan = {}, const ViewingConditions& viewing = {},
                                 int threads = 2);

}  // namespace wt
