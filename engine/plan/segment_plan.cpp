#include "engine/plan/segment_plan.hpp"

#include "engine/plan/segment_recursion.hpp"
#include "engine/scene/error.hpp"

#include <algorithm>

namespace wt {

const SegmentAnalysis& SegmentPlan::leaf_of(int frame) const {
  for (const SegmentAnalysis& s : leaves)
    if (frame >= s.segment.a && frame <= s.segment.b) return s;
  throw Error("segment plan: frame " + std::to_string(frame) + " lies in no segment");
}

SegmentPlan plan_segment(const Segment& initial, const std::function<const Frame&(int)>& keyframe,
                         const std::function<Camera(int)>& camera, int frame_count, AnimationQualityMetric& metric,
                         const PlanOptions& options) {
  SegmentPlan plan;
  SegmentRecursion recursion(initial, keyframe, camera, frame_count, &metric, options);
  while (auto leaf = recursion.next_leaf(&plan.analyses)) {
    plan.keyframes.insert(plan.keyframes.end(), {leaf->segment.a, leaf->segment.b});
    plan.leaves.push_back(*leaf);
  }
  std::sort(plan.keyframes.begin(), plan.keyframes.end());
  plan.keyframes.erase(std::unique(plan.keyframes.begin(), plan.keyframes.end()), plan.keyframes.end());
  return plan;
}

}  // namespace wt
