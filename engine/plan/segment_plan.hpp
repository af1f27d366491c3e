#pragma once
// The recursive keyframe placement of one initial segment (PLAN.md, steps 1-7): analyse
// [a, b] at its middle m; split at m (m becomes a ray-traced keyframe) while the metric
// says so and the segment is longer than 2; the segments that are not split are derived.
#include "engine/plan/segment_analysis.hpp"

#include <functional>
#include <vector>

namespace wt {

struct SegmentPlan {
  std::vector<SegmentAnalysis> analyses;  // every analysed segment, in the order analysed
  std::vector<SegmentAnalysis> leaves;    // the segments derived, in frame order
  std::vector<int> keyframes;             // sorted, a and b included
  // The leaf that holds frame f (a keyframe holds itself as a leaf's end).
  const SegmentAnalysis& leaf_of(int frame) const;
};

// keyframe(f): the traced keyframe f (the caller traces and keeps it); camera(f): frame f's
// camera, for 0 <= f < frame_count.
SegmentPlan plan_segment(const Segment& initial, const std::function<const Frame&(int)>& keyframe,
                         const std::function<Camera(int)>& camera, int frame_count, AnimationQualityMetric& metric,
                         const PlanOptions& options);

}  // namespace wt
