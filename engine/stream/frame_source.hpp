#pragma once
// The source stage: renders frame i of a walkthrough, in frame order, in one of the
// modes: `trace` (one sample per pixel), `reference` (adaptive supersampling), `fixed`
// (keyframes every N frames, the frames between derived by warping, blending and tracing
// the holes) or `hybrid` (the AQM-guided segment recursion decides the keyframes and the
// objects to re-trace). Keyframes come from the keyframe stage, which traces the next one
// while this one derives.
#include "budgets/frame_pool.hpp"
#include "engine/plan/key_spacing.hpp"
#include "engine/plan/segment_recursion.hpp"
#include "engine/scene/camera_path.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/stream/keyframe_stage.hpp"
#include "engine/trace/tracer.hpp"

#include <memory>
#include <optional>
#include <string>

namespace wt {

enum class RenderMode { Trace, Reference, Fixed, Hybrid };
RenderMode parse_mode(const std::string& word);
const char* mode_name(RenderMode mode);

struct FrameStats {
  bool key = true;
  bool reused = false;  // the camera rests: the keyframe itself, no warp
  std::size_t traced = 0, holes = 0, objects = 0, unseen = 0, edges = 0, pixels = 0;
  double aqm_seconds = 0;
  std::optional<SegmentAnalysis> segment;  // the derived segment that holds the frame
  std::vector<SegmentAnalysis> decisions;  // the analyses made while this frame was due
  std::uint64_t primary_rays = 0;
  double trace_seconds = 0, warp_seconds = 0, blend_seconds = 0;
  // Diffuse hits of the re-traced pixels' mirror and glass rays, and those whose shading
  // came from the keyframes (DeriveStats).
  std::uint64_t secondary_hits = 0, secondary_hits_from_keyframes = 0,
                secondary_hits_from_reflections = 0, secondary_hits_from_middle = 0;
  // Traced pixels shaded from the keyframes' pixels and from the middle frame's records
  // (DeriveStats), and the pixels traced ahead to derive the middle frame for them (on
  // the segment's first derived frame; its time is in this frame's).
  std::size_t from_keyframes = 0, from_middle = 0, middle_traced = 0;
};

class FrameSource {
 public:
  // account (may be null) receives the keyframes, the derive workspace and the metric.
  FrameSource(RenderMode mode, const Walkthrough& walk, const Tracer& tracer, int width,
              int height, int key_every, const PlacementOptions& plan = {},
              const ViewingConditions& viewing = {}, MemoryAccount* account = nullptr);
  ~FrameSource();
  // Frames must come in increasing order (a new run of frames may start anywhere).
  void render(int frame, Frame& out, FrameStats& stats);
  // Whether derived frames take the shading of their re-traced rays' diffuse hits from
  // the keyframes (DeriveOptions::keyframe_shading; the default).
  void set_keyframe_shading(bool on) { keyframe_shading_ = on; }
  // Whether each segment's middle frame is derived first and its traced pixels shade
  // the points of the segment's other frames that they hold (hybrid mode, with
  // keyframe shading; engine/warp/middle_frame_records.hpp; the default).
  void set_middle_shading(bool on) { middle_shading_ = on; }
  // Whether derived frames trace the pixels at edges between objects
  // (DeriveOptions::trace_edges; the default).
  void set_trace_edges(bool on) { trace_edges_ = on; }
  // Whether derived frames' traced diffuse pixels take their shading from the keyframes'
  // pixels that show them (DeriveOptions::traced_from_keyframes; the default).
  void set_traced_from_keyframes(bool on) { traced_from_keyframes_ = on; }
  // Whether the keyframes keep what their mirror and glass rays hit for those lookups
  // (Frame::reflections; the default). Before the first frame.
  void set_keyframe_reflections(bool on) {
    if (keys_) keys_->set_reflections(on);
  }
  // The most keyframes held at once (MemoryPlan::keyframes_held; 0: no bound). Where
  // the recursion needs more, the pending ones furthest ahead give up their place and
  // are traced again when they come (the frames do not change). Before the first frame.
  void set_keyframe_capacity(int keyframes) {
    if (keys_) keys_->set_capacity(keyframes);
  }
  // The metric's threads (1 or 2, MemoryPlan::metric_threads; the analyses do not
  // depend on it, one thread holds half its scratch). Before the first frame.
  void set_metric_threads(int threads) { metric_threads_ = threads; }
  // The last frame this source will be asked for (a range's or a chunk's last, with the
  // neighbours the filter needs): no keyframe past it is traced ahead (-1: no bound).
  void set_last_frame(int frame) { last_frame_ = frame; }
  // Keyframes traced again for want of a place.
  int keyframes_traced() const { return keys_ ? keys_->traced() : 0; }
  int keyframes_traced_again() const { return keys_ ? keys_->traced_again() : 0; }
  // Seconds the keyframe stage spent tracing (on its own thread).
  double keyframe_busy_seconds() const { return keys_ ? keys_->busy_seconds() : 0.0; }

 private:
  void render_fixed(int frame, Frame& out, FrameStats& stats);
  void render_hybrid(int frame, Frame& out, FrameStats& stats);
  void emit_keyframe(int frame, Frame& out, FrameStats& stats);
  void derive(int frame, const SegmentAnalysis* leaf, const Segment& seg, Frame& out,
              FrameStats& stats);
  // Derives the leaf's middle frame into `out` (the slot of the leaf's first derived
  // frame, which is derived next) and keeps its traced pixels' records.
  void prepare_middle(const SegmentAnalysis& leaf, Frame& out, FrameStats& stats);
  // Starts the trace of the keyframe that ends the initial segment after `seg`.
  void prefetch_after(const Segment& seg);

  RenderMode mode_;
  const Walkthrough& walk_;
  const Tracer& tracer_;
  int width_, height_;
  KeySpacing spacing_;
  PlacementOptions placement_;
  ViewingConditions viewing_;
  MemoryAccount* account_;
  bool keyframe_shading_ = true;
  std::unique_ptr<KeyframeStage> keys_;
  DeriveWorkspace workspace_;
  AccountedBytes workspace_bytes_;
  std::unique_ptr<AnimationQualityMetric> metric_;  // built on first use (FFT plans)
  AccountedBytes metric_bytes_;
  int metric_threads_ = 2;
  int last_frame_ = -1;
  std::unique_ptr<SegmentRecursion> recursion_;  // of the current initial segment
  std::optional<SegmentAnalysis> leaf_;          // the current segment to derive
  bool middle_shading_ = true;
  bool trace_edges_ = true;
  bool traced_from_keyframes_ = true;
  bool middle_pending_ = false;  // the leaf's middle frame is still to be derived
  // Its records, while the leaf is derived (in turn with the segment analysis, whose
  // bytes they borrow: analysis_beyond_derive_bytes).
  std::unique_ptr<KeyframeReflections> middle_;
  std::unique_ptr<KeyframeReflections> middle_reflections_;  // its mirror and glass hits
};

}  // namespace wt
