#include "engine/plan/segment_recursion.hpp"

#include "engine/util/error.hpp"

#include <algorithm>

namespace wt {

SegmentRecursion::SegmentRecursion(const Segment& initial,
                                   std::function<const Frame&(int)> keyframe,
                                   std::function<Camera(int)> camera, int frame_count,
                                   AnimationQualityMetric* metric,
                                   const PlacementOptions& options, WarpPair* warps)
    : initial_(initial),
      keyframe_(std::move(keyframe)),
      camera_(std::move(camera)),
      frame_count_(frame_count),
      metric_(metric),
      options_(options),
      warps_(warps),
      pending_{initial} {}

std::vector<int> SegmentRecursion::pending_keyframes() const {
  std::vector<int> keys;
  for (const Segment& s : pending_) keys.insert(keys.end(), {s.a, s.b});
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

std::optional<SegmentAnalysis> SegmentRecursion::next_leaf(
    std::vector<SegmentAnalysis>* analyses) {
  while (!pending_.empty()) {
    const Segment seg = pending_.back();
    pending_.pop_back();
    if (seg.b - seg.a < 2) {  // nothing in between: no analysis needed
      SegmentAnalysis leaf;
      leaf.segment = seg;
      return leaf;
    }
    if (!metric_)
      throw Error("segment recursion: a segment with frames in between needs the metric");
    const int m = seg.middle();
    const Frame& a = keyframe_(seg.a);
    const Frame& b = keyframe_(seg.b);
    const Camera cm = camera_(m);
    const Camera before = camera_(m - 1), after = camera_(m + 1);
    SegmentAnalysis r = analyse_segment(seg, a, b, cm, m > 0 ? &before : nullptr,
                                        m + 1 < frame_count_ ? &after : nullptr, *metric_,
                                        options_, warps_);
    if (analyses) analyses->push_back(r);
    if (r.split) {
      pending_.push_back({m, seg.b});  // visited after the left half
      pending_.push_back({seg.a, m});
      continue;
    }
    // The camera rests only if every frame in the segment has keyframe a's camera.
    if (r.camera_at_rest) {
      const Camera k = keyframe_(seg.a).camera;
      for (int f = seg.a + 1; f < seg.b && r.camera_at_rest; ++f) {
        const Camera c = camera_(f);
        r.camera_at_rest = same_pose(c, k);
      }
    }
    return r;
  }
  return std::nullopt;
}

}  // namespace wt
