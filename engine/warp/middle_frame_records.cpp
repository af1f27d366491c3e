#include "engine/warp/middle_frame_records.hpp"

#include "engine/texture/footprint.hpp"
#include "engine/texture/retexture.hpp"
#include "engine/warp/keyframe_reflections.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

std::size_t middle_frame_record_cap(int width, int height) {
  const double pixels = static_cast<double>(std::max(width, 0)) * std::max(height, 0);
  return static_cast<std::size_t>(kMiddleRecordShare * pixels);
}

SecondaryHits middle_frame_records(const Frame& frame, const Scene& scene,
                                   bool prefilter_textures, std::size_t max_records) {
  SecondaryHits records;
  const Camera& camera = frame.camera;
  const int w = frame.width(), h = frame.height();
  // As many as there are traced pixels (at most the cap), so that the list holds no
  // more than the memory plan's records.
  std::size_t traced = 0;
  for (std::size_t i = 0; i < frame.traced.size(); ++i) traced += frame.traced[i] != 0;
  records.reserve(std::min(traced, max_records));
  for (int y = 0; y < h && records.size() < max_records; ++y)
    for (int x = 0; x < w && records.size() < max_records; ++x) {
      if (!frame.traced(x, y)) continue;
      const std::uint32_t id = frame.id(x, y);
      const float depth = frame.depth(x, y);
      if (id == 0 || id > scene.objects.size() || !std::isfinite(depth) || !(depth > 0))
        continue;
      const Material& m = scene.materials[scene.objects[id - 1].material];
      // Diffuse light only (a highlight or an emitter depends on the view); an image
      // map's albedo needs a ray.
      if (m.kind != MaterialClass::Diffuse || m.diffuse_map >= 0) continue;
      const V3f n = frame.normal(x, y);
      const double u = x + 0.5, v = y + 0.5;
      const V3f albedo =
          m.pattern != Pattern::None
              ? primary_albedo(m, camera, u, v, depth, n, prefilter_textures)
              : m.diffuse;
      const V3f shading = demodulate(frame.color(x, y), albedo);
      if (!std::isfinite(shading.x) || !std::isfinite(shading.y) ||
          !std::isfinite(shading.z))
        continue;
      // The tracer's point: the direction has camera z = 1, so the depth is its t.
      const Imath::V3d d = camera.ray_direction(u, v);
      const V3f p(static_cast<float>(camera.eye.x + d.x * depth),
                  static_cast<float>(camera.eye.y + d.y * depth),
                  static_cast<float>(camera.eye.z + d.z * depth));
      const V3f dir(static_cast<float>(d.x), static_cast<float>(d.y),
                    static_cast<float>(d.z));
      const float footprint =
          footprint_size(primary_footprint(camera, dir / dir.length(), n, depth, 1.0f));
      records.emplace_back(p, n, id, footprint, shading);
    }
  records.shrink_to_fit();  // here, before the records' sort and table are held beside
  return records;
}

std::size_t middle_frame_reflection_cap(int width, int height) {
  return static_cast<std::size_t>(std::max(width, 0)) *
         static_cast<std::size_t>(std::max(height, 0)) / 4;
}

std::size_t middle_frame_records_bytes(int width, int height) {
  const std::size_t pixels = middle_frame_record_cap(width, height);
  const std::size_t hits = middle_frame_reflection_cap(width, height);
  // The hits while the frame is traced (a band of tiles' apart), then beside them the
  // pixels' records and their sort, then the hits' sort.
  return KeyframeReflections::bytes_for(pixels) + KeyframeReflections::bytes_for(hits) +
         std::max({secondary_hits_band_bytes(width),
                   KeyframeReflections::build_bytes(pixels),
                   KeyframeReflections::build_bytes(hits)});
}

}  // namespace wt
