#include "engine/run/run_memory.hpp"

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/plan/segment_analysis.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/stream/frame_stream.hpp"

namespace wt {

std::int64_t writer_bytes(int width, int height, bool exr, bool png, bool video) {
  const std::int64_t n = std::int64_t{width} * height;
  std::int64_t b = 0;
  if (exr)
    b += n * (6 * 4 + 3 * 4 + 8);  // flow planes, colour as float, OpenEXR's line buffers
  if (png) b += n * 8;             // 16-bit RGB rows
  if (video) b += n * 6;           // one frame of rgb48le, the largest format
  return b;
}

RunShape render_shape(const RenderShapeInputs& in) {
  RunShape s;
  const int w = in.width, h = in.height;
  s.frame_bytes = static_cast<std::int64_t>(frame_bytes(w, h) + sizeof(StreamFrame));
  s.halo = in.halo;
  s.keyframes = in.mode == RenderMode::Fixed || in.mode == RenderMode::Hybrid;
  s.recursion = in.mode == RenderMode::Hybrid;
  s.key_every = in.key_every;
  s.derive_bytes = static_cast<std::int64_t>(derive_working_set_bytes(w, h));
  s.analysis_bytes = static_cast<std::int64_t>(
      AnimationQualityMetric::working_set_bytes(w, h) + analysis_working_set_bytes(w, h));
  s.filter_bytes =
      in.filtering ? static_cast<std::int64_t>(filter_working_set_bytes(w, h)) : 0;
  s.output_bytes =
      static_cast<std::int64_t>(output_buffer_bytes(w, h, in.filtering, in.exr)) +
      writer_bytes(w, h, in.exr, in.png, in.video);
  if (in.scene) {
    s.scene_bytes = static_cast<std::int64_t>(in.scene->bytes());
    s.bvh_bytes =
        static_cast<std::int64_t>(in.scene->triangle_count()) * kBvhBytesPerTriangle +
        static_cast<std::int64_t>(in.scene->objects.size()) * kBvhBytesPerObject;
  }
  s.lighting_bytes = in.lighting_bytes;
  return s;
}

}  // namespace wt
