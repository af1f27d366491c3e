#include "engine/plan/segment_plan.hpp"

#include "engine/scene/error.hpp"

#include <algorithm>

namespace wt {

const SegmentAnalysis& SegmentPlan::leaf_of(int frame) const {
  for (const SegmentAnalysis& s : leaves)
    if (frame >= s.segment.a && frame <= s.segment.b) return s;
  throw Error("segment plan: frame " + std::to_string(frame) + " lies in no segment");
}

namespace {
void recurse(const Segment& seg, const std::function<const Frame&(int)>& keyframe, const std::function<Camera(int)>& camera,
             int frame_count, AnimationQualityMetric& metric, const PlanOptions& options, SegmentPlan& plan) {
  if (seg.b - seg.a < 2) {  // nothing in between: no analysis needed
    SegmentAnalysis leaf;
    leaf.segment = seg;
    plan.leaves.push_back(leaf);
    return;
  }
  const int m = seg.middle();
  const Frame& a = keyframe(seg.a);
  const Frame& b = keyframe(seg.b);
  const Camera cm = camera(m);
  const Camera before = camera(m - 1), after = camera(m + 1);
  SegmentAnalysis r = analyse_segment(seg, a, b, cm, m > 0 ? &before : nullptr, m + 1 < frame_count ? &after : nullptr, metric, options);
  plan.analyses.push_back(r);
  if (r.split) {
    plan.keyframes.push_back(m);
    recurse({seg.a, m}, keyframe, camera, frame_count, metric, options, plan);
    recurse({m, seg.b}, keyframe, camera, frame_count, metric, options, plan);
  } else {
    plan.leaves.push_back(r);
  }
}
}  // namespace

SegmentPlan plan_segment(const Segment& initial, const std::function<const Frame&(int)>& keyframe,
                         const std::function<Camera(int)>& camera, int frame_count, AnimationQualityMetric& metric,
                         const PlanOptions& options) {
  SegmentPlan plan;
  plan.keyframes = {initial.a, initial.b};
  recurse(initial, keyframe, camera, frame_count, metric, options, plan);
  std::sort(plan.keyframes.begin(), plan.keyframes.end());
  plan.keyframes.erase(std::unique(plan.keyframes.begin(), plan.keyframes.end()), plan.keyframes.end());
  // A segment where the camera rests only if every frame in it has the keyframes' camera.
  for (SegmentAnalysis& leaf : plan.leaves)
    if (leaf.camera_at_rest)
      for (int f = leaf.segment.a + 1; f < leaf.segment.b && leaf.camera_at_rest; ++f) {
        const Camera c = camera(f), k = keyframe(leaf.segment.a).camera;
        leaf.camera_at_rest = c.eye == k.eye && c.rotation == k.rotation && c.focal == k.focal;
      }
  return plan;
}

}  // namespace wt
