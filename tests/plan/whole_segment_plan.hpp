#pragma once
// For tests: the whole recursive keyframe placement of one initial segment at once, as
// SegmentRecursion walks it (PLAN.md, steps 1-7): analyse
// [a, b] at its middle m; split at m (m becomes a ray-traced keyframe) while the metric
// says so and the segment is longer than 2; the segments that are not split are derived.
#include "engine/plan/segment_recursion.hpp"
#include "engine/util/error.hpp"

#include <algorithm>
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

inline const SegmentAnalysis& SegmentPlan::leaf_of(int frame) const {
  for (const SegmentAnalysis& s : leaves)
    if (frame >= s.segment.a && frame <= s.segment.b) return s;
  throw Error("segment plan: frame " + std::to_string(frame) + " lies in no segment");
}

// keyframe(f): the traced keyframe f (the caller traces and keeps it); camera(f): frame
// f's camera, for 0 <= f < frame_count.
inline SegmentPlan plan_segment(const Segment& initial,
                                const std::function<const Frame&(int)>& keyframe,
                                const std::function<Camera(int)>& camera, int frame_count,
                                AnimationQualityMetric& metric,
                                const PlacementOptions& options) {
  SegmentPlan plan;
  SegmentRecursion recursion(initial, keyframe, camera, frame_count, &metric, options);
  while (auto leaf = recursion.next_leaf(&plan.analyses)) {
    plan.keyframes.insert(plan.keyframes.end(), {leaf->segment.a, leaf->segment.b});
    plan.leaves.push_back(*leaf);
  }
  std::sort(plan.keyframes.begin(), plan.keyframes.end());
  plan.keyframes.erase(std::unique(plan.keyframes.begin(), plan.keyframes.end()),
                       plan.keyframes.end());
  return plan;
}

}  // namespace wt
