#pragma once
// The hybrid against ray tracing every frame (issue 6's measure): a run renders a range
// of frames (RunOptions as given: mode, filter and the rest), keeping each frame's
// colour; then each frame is traced with the same camera and the AQM compares the two at
// the traced frame's velocities. The two passes run one after the other, so that their
// wall times can be compared.
#include "engine/run/render_run.hpp"

#include <vector>

namespace wt {

struct FrameComparison {
  int frame = 0;
  bool key = false;
  double traced_share = 0, hole_share = 0,
         object_share = 0;  // of the run's frame's pixels
  double above_1jnd = 0;    // AQM share of pixels with P >= 0.75, run vs trace
};

struct HybridEvaluation {
  std::vector<FrameComparison> frames;
  double hybrid_seconds =
      0;  // the run (after its set-up), its keyframe stage's thread included
  double trace_seconds = 0;  // tracing every frame (the metric's time not counted)
  std::string scene_name;
  int keyframes() const;
  double mean_traced_share() const;
  double max_traced_share() const;
  double mean_above_1jnd() const;
  double mean_above_1jnd_derived() const;  // over the derived frames only (0 if none)
};

// The run's frames against traces of the same cameras; the metric runs with the run's
// viewing conditions (fps: the path's unless given) and `metric_threads` (1 or 2).
HybridEvaluation evaluate_hybrid(const RunOptions& options, int metric_threads = 2);

}  // namespace wt
