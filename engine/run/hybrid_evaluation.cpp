#include "engine/run/hybrid_evaluation.hpp"

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/pixel_flow.hpp"

#include <algorithm>
#include "engine/util/timing.hpp"

#include <chrono>

namespace wt {

namespace {

template <class Value>
double mean_of(const std::vector<FrameComparison>& frames, Value&& value,
               bool derived_only = false) {
  double sum = 0;
  std::size_t n = 0;
  for (const FrameComparison& f : frames) {
    if (derived_only && f.key) continue;
    sum += value(f);
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}
}  // namespace

int HybridEvaluation::keyframes() const {
  return static_cast<int>(std::count_if(frames.begin(), frames.end(),
                                        [](const FrameComparison& f) { return f.key; }));
}
double HybridEvaluation::mean_traced_share() const {
  return mean_of(frames, [](const FrameComparison& f) { return f.traced_share; });
}
double HybridEvaluation::max_traced_share() const {
  double m = 0;
  for (const FrameComparison& f : frames) m = std::max(m, f.traced_share);
  return m;
}
double HybridEvaluation::mean_above_1jnd() const {
  return mean_of(frames, [](const FrameComparison& f) { return f.above_1jnd; });
}
double HybridEvaluation::mean_above_1jnd_derived() const {
  return mean_of(
      frames, [](const FrameComparison& f) { return f.above_1jnd; }, true);
}

HybridEvaluation evaluate_hybrid(const RunOptions& options, int metric_threads) {
  HybridEvaluation r;
  const int width = options.width, height = options.height;
  const double pixels = static_cast<double>(width) * static_cast<double>(height);
  RenderRun run(options);
  r.scene_name = run.setup().scene_name;
  const Walkthrough& walk = run.walkthrough();
  // Pass 1: the run, keeping each frame's colour (the comparison needs the traces, which
  // would otherwise compete with the keyframe stage's thread for the cores).
  std::vector<Plane<V3f>> colors;
  RunHooks hooks;
  hooks.frame = [&](const RunFrame& f) {
    colors.push_back(f.color);
    FrameComparison c;
    c.frame = f.frame.index;
    c.key = f.stats.key;
    c.traced_share = static_cast<double>(f.stats.traced) / pixels;
    c.hole_share = static_cast<double>(f.stats.holes) / pixels;
    c.object_share = static_cast<double>(f.stats.objects) / pixels;
    r.frames.push_back(c);
  };
  auto t0 = Clock::now();
  run.run(hooks);
  r.hybrid_seconds = seconds_since(t0);
  // Pass 2: trace and compare.
  ViewingConditions viewing = options.viewing;
  if (!(viewing.fps > 0)) viewing.fps = walk.path().fps();
  AnimationQualityMetric metric(width, height, viewing, metric_threads);
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    const int f = r.frames[k].frame;
    Frame traced(f, walk.camera(f, width, height));
    t0 = Clock::now();
    run.tracer().trace(traced);
    r.trace_seconds += seconds_since(t0);
    const Camera before = walk.camera(std::max(f - 1, 0), width, height);
    const Camera after =
        walk.camera(std::min(f + 1, walk.frame_count() - 1), width, height);
    const FrameFlow flow =
        frame_flow(traced.camera, traced.depth, f > 0 ? &before : nullptr, nullptr,
                   f + 1 < walk.frame_count() ? &after : nullptr, nullptr);
    r.frames[k].above_1jnd =
        metric.compare(traced.color, colors[k], image_velocity(flow)).share_above_1jnd;
  }
  return r;
}

}  // namespace wt
