#include "tools/walkthrough/frame_source.hpp"

#include "engine/scene/error.hpp"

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
  throw Error("--mode '" + word + "': this build renders trace, reference and fixed (hybrid needs the metric's planner)");
}

FrameSource::FrameSource(RenderMode mode, const Walkthrough& walk, const Tracer& tracer, int width, int height, int key_every)
    : mode_(mode), walk_(walk), tracer_(tracer), width_(width), height_(height), spacing_(walk.frame_count(), key_every) {}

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
