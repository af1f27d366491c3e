#pragma once
// The recursive keyframe placement of one initial segment (PLAN.md, steps 1-7), walked
// depth first and left to right so that the segments to derive come out in frame order
// while the recursion runs: only the keyframes of the current segment and the right ends
// of the pending siblings are needed at any time (log2 of the segment length deep),
// which is what lets a stream hold a bounded number of keyframes.
#include "engine/plan/segment_analysis.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace wt {

class SegmentRecursion {
 public:
  // keyframe(f): the traced keyframe f (the caller traces and keeps it until the leaves
  // have passed it); camera(f): frame f's camera, 0 <= f < frame_count. warps (may be
  // null: the analyses make their own) holds the analyses' two warps between calls.
  SegmentRecursion(const Segment& initial, std::function<const Frame&(int)> keyframe,
                   std::function<Camera(int)> camera, int frame_count,
                   AnimationQualityMetric* metric, const PlacementOptions& options,
                   WarpPair* warps = nullptr);

  // The next segment to derive, in frame order (analysing and splitting on the way); none
  // once the initial segment is covered. The analyses made on the way are appended to
  // `analyses` (when not null).
  std::optional<SegmentAnalysis> next_leaf(
      std::vector<SegmentAnalysis>* analyses = nullptr);
  const Segment& initial() const { return initial_; }
  // The keyframes whose warps are still to come: the ends of the pending segments.
  std::vector<int> pending_keyframes() const;

 private:
  Segment initial_;
  std::function<const Frame&(int)> keyframe_;
  std::function<Camera(int)> camera_;
  int frame_count_;
  AnimationQualityMetric* metric_;
  PlacementOptions options_;
  WarpPair* warps_;
  std::vector<Segment> pending_;  // a stack: the next segment to visit on top
};

}  // namespace wt
