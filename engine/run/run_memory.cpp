#include "engine/run/run_memory.hpp"

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/filter/coverage_antialiasing.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/plan/segment_analysis.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/stream/frame_stream.hpp"
#include "engine/stream/keyframe_stage.hpp"
#include "engine/util/error.hpp"

#include <algorithm>

namespace wt {

std::int64_t writer_bytes(int width, int height, bool exr, bool flow, bool png,
                          bool video) {
  const std::int64_t n = std::int64_t{width} * height;
  std::int64_t b = 0;
  if (exr) b += n * (3 * 4 + 8);    // colour as float, OpenEXR's line buffers
  if (exr && flow) b += n * 6 * 4;  // the flow planes
  if (png) b += n * 8;              // 16-bit RGB rows
  if (video) b += n * 6;            // one frame of rgb48le, the largest format
  return b;
}

Antialiasing parse_antialiasing(const std::string& word) {
  if (word == "none") return Antialiasing::None;
  if (word == "coverage") return Antialiasing::Coverage;
  if (word == "paper") return Antialiasing::Paper;
  throw UsageError("--filter '" + word + "': expected coverage, paper or none");
}

CoverageDetection parse_coverage_detection(const std::string& word) {
  if (word == "probes") return CoverageDetection::Probes;
  if (word == "grow") return CoverageDetection::Grow;
  if (word == "rooks") return CoverageDetection::Rooks;
  throw UsageError("--coverage-detection '" + word + "': expected probes, grow or rooks");
}

const char* coverage_detection_name(CoverageDetection d) {
  switch (d) {
    case CoverageDetection::Probes: return "probes";
    case CoverageDetection::Grow: return "grow";
    case CoverageDetection::Rooks: return "rooks";
  }
  return "?";
}

const char* antialiasing_name(Antialiasing a) {
  switch (a) {
    case Antialiasing::None: return "none";
    case Antialiasing::Coverage: return "coverage";
    case Antialiasing::Paper: return "paper";
  }
  return "?";
}

int run_halo(Antialiasing effective, bool flow) {
  if (effective == Antialiasing::Paper) return FilterOptions{}.temporal_taps / 2;
  return flow ? 1 : 0;
}

RunShape render_shape(const RenderShapeInputs& in) {
  RunShape s;
  const int w = in.width, h = in.height;
  const Antialiasing aa = effective_antialiasing(in.antialiasing, in.mode);
  const bool filtering = aa != Antialiasing::None;
  s.frame_bytes = static_cast<std::int64_t>(frame_bytes(w, h) + sizeof(StreamFrame));
  const bool reflections = in.scene && in.scene->has_mirrors_or_glass();
  s.keyframe_bytes = static_cast<std::int64_t>(keyframe_bytes(w, h, reflections) +
                                               sizeof(TracedKeyframe));
  if (reflections)
    s.keyframe_trace_bytes = static_cast<std::int64_t>(keyframe_trace_bytes(w, h));
  s.halo = run_halo(aa, in.exr && in.flow);
  s.keyframes = in.mode == RenderMode::Fixed || in.mode == RenderMode::Hybrid;
  s.recursion = in.mode == RenderMode::Hybrid;
  s.key_every = in.key_every;
  s.derive_bytes = static_cast<std::int64_t>(derive_working_set_bytes(w, h));
  s.analysis_bytes =
      static_cast<std::int64_t>(analysis_beyond_derive_bytes(w, h, 2, in.stats));
  s.metric_thread_bytes =
      s.analysis_bytes -
      static_cast<std::int64_t>(analysis_beyond_derive_bytes(w, h, 1, in.stats));
  s.filter_bytes = static_cast<std::int64_t>(
      aa == Antialiasing::Paper      ? filter_working_set_bytes(w, h)
      : aa == Antialiasing::Coverage ? coverage_working_set_bytes(w, h)
                                     : 0);
  s.output_bytes =
      static_cast<std::int64_t>(output_buffer_bytes(w, h, filtering, in.exr && in.flow));
  s.writer_bytes = writer_bytes(w, h, in.exr, in.flow, in.png, in.video);
  if (in.scene) {
    s.scene_bytes = static_cast<std::int64_t>(in.scene->bytes());
    s.bvh_bytes =
        static_cast<std::int64_t>(in.scene->triangle_count()) * kBvhBytesPerTriangle +
        static_cast<std::int64_t>(in.scene->objects.size()) * kBvhBytesPerObject;
  }
  s.lighting_bytes = in.lighting_bytes;
  s.lighting_setup_bytes = std::max(in.lighting_setup_bytes, in.lighting_bytes);
  s.texture_bytes = in.texture_bytes;
  return s;
}

}  // namespace wt
