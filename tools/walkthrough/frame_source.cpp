#include "tools/walkthrough/frame_source.hpp"

#include "engine/scene/error.hpp"

#include <algorithm>
#include <chrono>

namespace wt {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

RenderMode parse_mode(const std::string& word) {
  if (word == "trace") return RenderMode::Trace;
  if (word == "reference") return RenderMode::Reference;
  if (word == "fixed") return RenderMode::Fixed;
  if (word == "hybrid") return RenderMode::Hybrid;
  throw Error("--mode '" + word + "': expected hybrid, fixed, trace or reference");
}

FrameSource::FrameSource(RenderMode mode, const Walkthrough& walk, const Tracer& tracer, int width, int height, int key_every,
                         const PlanOptions& plan, const ViewingConditions& viewing)
    : mode_(mode),
      walk_(walk),
      tracer_(tracer),
      width_(width),
      height_(height),
      spacing_(walk.frame_count(), key_every),
      plan_options_(plan),
      viewing_(viewing) {}

Frame FrameSource::render_hybrid(int frame, FrameStats& stats) {
  const Segment initial = spacing_.segment_of(frame);
  if (initial.a != planned_.a || initial.b != planned_.b) {
    for (auto it = keys_.begin(); it != keys_.end();) it = it->first < initial.a ? keys_.erase(it) : std::next(it);
    if (!metric_) metric_ = std::make_unique<AnimationQualityMetric>(width_, height_, viewing_);
    plan_ = plan_segment(
        initial, [&](int f) -> const Frame& { return keyframe(f, stats); }, [&](int f) { return walk_.camera(f, width_, height_); },
        walk_.frame_count(), *metric_, plan_options_);
    planned_ = initial;
    stats.decisions = plan_->analyses;
    for (const SegmentAnalysis& a : plan_->analyses) {
      stats.aqm_seconds += a.aqm_seconds;
      stats.warp_seconds += a.warp_seconds;
    }
  }
  if (std::binary_search(plan_->keyframes.begin(), plan_->keyframes.end(), frame)) {
    const Frame& key = keyframe(frame, stats);
    stats.traced = stats.pixels;
    return key;
  }
  const SegmentAnalysis& leaf = plan_->leaf_of(frame);
  stats.key = false;
  stats.segment = leaf;
  // Keyframes of the segments already passed are no longer needed.
  for (auto it = keys_.begin(); it != keys_.end();) it = it->first < leaf.segment.a ? keys_.erase(it) : std::next(it);
  const Frame& a = keyframe(leaf.segment.a, stats);
  if (leaf.camera_at_rest) {
    Frame f = a;  // the camera rests: the keyframe is the frame
    f.index = frame;
    f.traced.fill(0);
    stats.reused = true;
    return f;
  }
  const Frame& b = keyframe(leaf.segment.b, stats);
  DeriveOptions options;
  options.retrace_objects = leaf.retrace_objects;
  DeriveStats ds;
  Frame f = derive_frame(frame, walk_.camera(frame, width_, height_), a, b, tracer_, options, nullptr, &ds);
  stats.traced = ds.traced;
  stats.holes = ds.holes;
  stats.objects = ds.objects;
  stats.warp_seconds += ds.warp_seconds;
  stats.blend_seconds = ds.blend_seconds;
  stats.trace_seconds += ds.trace_seconds;
  return f;
}

const Frame& FrameSource::keyframe(int frame, FrameStats& stats) {
  auto it = keys_.find(frame);
  if (it != keys_.end()) return it->second;
  Frame key(frame, walk_.camera(frame, width_, height_));
  const auto t0 = std::chrono::steady_clock::now();
  stats.primary_rays += tracer_.trace(key).primary_rays;
  stats.trace_seconds += seconds_since(t0);
  return keys_.emplace(frame, std::move(key)).first->second;
}

Frame FrameSource::render(int frame, FrameStats& stats) {
  stats = FrameStats{};
  stats.pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (mode_ == RenderMode::Hybrid) return render_hybrid(frame, stats);
  if (mode_ != RenderMode::Fixed) {
    Frame f(frame, walk_.camera(frame, width_, height_));
    const auto t0 = std::chrono::steady_clock::now();
    stats.primary_rays = (mode_ == RenderMode::Reference ? tracer_.trace_reference(f) : tracer_.trace(f)).primary_rays;
    stats.trace_seconds = seconds_since(t0);
    stats.traced = stats.pixels;
    return f;
  }
  const Segment seg = spacing_.segment_of(frame);
  // Keyframes before this segment are no longer needed.
  for (auto it = keys_.begin(); it != keys_.end();) it = it->first < seg.a ? keys_.erase(it) : std::next(it);
  if (spacing_.is_keyframe(frame)) {
    const Frame& key = keyframe(frame, stats);
    stats.traced = stats.pixels;
    return key;
  }
  const Frame& a = keyframe(seg.a, stats);
  const Frame& b = keyframe(seg.b, stats);
  DeriveStats ds;
  Frame f = derive_frame(frame, walk_.camera(frame, width_, height_), a, b, tracer_, DeriveOptions{}, nullptr, &ds);
  stats.key = false;
  stats.traced = ds.traced;
  stats.holes = ds.holes;
  stats.warp_seconds = ds.warp_seconds;
  stats.blend_seconds = ds.blend_seconds;
  stats.trace_seconds += ds.trace_seconds;
  return f;
}

}  // namespace wt
