#pragma once
// Renders frame i of a walkthrough in one of the non-adaptive modes: `trace` (one sample
// per pixel), `reference` (adaptive supersampling) or `fixed` (keyframes every N frames,
// the frames between derived by warping, blending and tracing the holes). Keyframes are
// traced once and kept while their segment lasts.
#include "engine/plan/key_spacing.hpp"
#include "engine/plan/segment_plan.hpp"
#include "engine/scene/camera_path.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/derive_frame.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>

namespace wt {

enum class RenderMode { Trace, Reference, Fixed, Hybrid };
RenderMode parse_mode(const std::string& word);

struct FrameStats {
  bool key = true;
  bool reused = false;  // the camera rests: the keyframe itself, no warp
  std::size_t traced = 0, holes = 0, objects = 0, pixels = 0;
  double aqm_seconds = 0;
  std::optional<SegmentAnalysis> segment;    // the derived segment that holds the frame
  std::vector<SegmentAnalysis> decisions;    // on an initial segment's first frame: every analysis
  std::uint64_t primary_rays = 0;
  double trace_seconds = 0, warp_seconds = 0, blend_seconds = 0;
};

class FrameSource {
 public:
  FrameSource(RenderMode mode, const Walkthrough& walk, const Tracer& tracer, int width, int height, int key_every,
              const PlanOptions& plan = {}, const ViewingConditions& viewing = {});
  Frame render(int frame, FrameStats& stats);

 private:
  const Frame& keyframe(int frame, FrameStats& stats);

  RenderMode mode_;
  const Walkthrough& walk_;
  const Tracer& tracer_;
  int width_, height_;
  KeySpacing spacing_;
  Frame render_hybrid(int frame, FrameStats& stats);

  std::map<int, Frame> keys_;  // the keyframes of the current segment
  PlanOptions plan_options_;
  ViewingConditions viewing_;
  std::unique_ptr<AnimationQualityMetric> metric_;  // built on first use (FFT plans)
  std::optional<SegmentPlan> plan_;                 // of the current initial segment
  Segment planned_{-1, -1};
};

}  // namespace wt
