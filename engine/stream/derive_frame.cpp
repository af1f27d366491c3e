#include "engine/stream/derive_frame.hpp"

#include "engine/texture/retexture.hpp"

#include <algorithm>
#include "engine/util/timing.hpp"

#include <chrono>
#include <stdexcept>

namespace wt {

void derive_frame(const Frame& key_a, const Frame& key_b, const Tracer& tracer,
                  Frame& frame, const DeriveOptions& options, DeriveStats* stats,
                  DeriveWorkspace* workspace) {
  const Camera& camera = frame.camera;
  if (frame.color.width() != camera.width || frame.color.height() != camera.height ||
      frame.traced.width() != camera.width || frame.traced.height() != camera.height)
    throw std::invalid_argument(
        "derive_frame: the frame's planes differ from its camera's size");
  DeriveStats local_stats;
  DeriveStats& st = stats ? *stats : local_stats;
  st = DeriveStats{};
  DeriveWorkspace local_workspace;
  DeriveWorkspace& ws = workspace ? *workspace : local_workspace;

  auto start = std::chrono::steady_clock::now();
  // The warps carry shading where they re-texture; the albedo is applied once, after the
  // blend, at the blended pixel's depth and normal.
  WarpOptions warp_options = retexturing_warp(tracer, options.warp);
  warp_options.remodulate = false;
  warp(key_a, camera, ws.warps.from_a, warp_options, &ws.warps.scratch);
  warp(key_b, camera, ws.warps.from_b, warp_options, &ws.warps.scratch);
  st.warp_seconds = seconds_since(start);

  start = std::chrono::steady_clock::now();
  const int span = key_b.index - key_a.index;
  const double time =
      span != 0 ? static_cast<double>(frame.index - key_a.index) / span : 0.5;
  Plane<std::uint8_t> mask =
      blend(ws.warps.from_a, ws.warps.from_b, time, frame, options.blend);
  const auto& retrace = options.retrace_objects;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    st.holes += mask[i];
    if (!mask[i] && !retrace.empty() &&
        std::binary_search(retrace.begin(), retrace.end(), frame.id[i])) {
      mask[i] = 1;
      ++st.objects;
    }
    st.traced += mask[i];
  }
  if (options.trace_edges) {
    st.edges = mark_object_edges(frame.id, mask);
    st.traced += st.edges;
  }
  if (options.probe.spacing > 0) {
    VisibilityProbeStats probe;
    probe_visibility(
        frame,
        [&tracer](const Camera& c, std::span<const V2d> p, std::span<PrimaryHit> h) {
          tracer.intersect(c, p, h);
        },
        options.probe, mask, &probe, &ws.probe);
    st.unseen = probe.marked;
    st.traced += probe.marked;
    st.probes = probe.probes;
    st.failed_probes = probe.failed;
  }
  apply_albedo(frame.color, camera, frame.depth, frame.normal, frame.id, warp_options,
               &mask);
  frame.traced.fill(0);
  st.blend_seconds = seconds_since(start);

  start = std::chrono::steady_clock::now();
  if (st.traced > 0) {
    KeyframeShadingOptions shading;
    shading.primary_from_keyframes = options.traced_from_keyframes;
    const KeyframeShading lookup(key_a, key_b, time, warp_options, shading,
                                 options.middle, options.middle_reflections);
    tracer.trace_masked(frame, mask, options.keyframe_shading ? &lookup : nullptr,
                        options.secondary_hits, options.max_secondary_hits);
    st.from_keyframes = lookup.primary_from_keyframes();
    st.from_middle = lookup.primary_found();
    st.secondary_hits = lookup.asked();
    st.secondary_hits_from_keyframes = lookup.found();
    st.secondary_hits_from_reflections = lookup.found_in_reflections();
    st.secondary_hits_from_middle = lookup.found_in_middle();
  }
  st.trace_seconds = seconds_since(start);
}

std::size_t mark_object_edges(const Plane<std::uint32_t>& id, Plane<std::uint8_t>& mask) {
  const int w = id.width(), h = id.height();
  // The test reads ids only, so marking as it goes changes no other pixel's verdict.
  std::size_t marked = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t own = id(x, y);
      if (own == 0 || mask(x, y)) continue;
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const std::uint32_t other = id(xx, yy);
          edge = other != own && other != 0;
        }
      if (edge) {
        mask(x, y) = 1;
        ++marked;
      }
    }
  return marked;
}

WarpOptions retexturing_warp(const Tracer& tracer, WarpOptions base) {
  base.textures = &tracer.scene();
  base.prefilter_textures = tracer.options().prefilter_textures;
  if (RetexturedObjects(&tracer.scene()).any_image())
    base.image_albedo = [&tracer](const Camera& camera, const Plane<std::uint32_t>& id,
                                  const Plane<std::uint8_t>* skip, Plane<V3f>& albedo) {
      tracer.image_albedo(camera, id, skip, albedo);
    };
  return base;
}

std::size_t derive_working_set_bytes(int width, int height, int probe_spacing) {
  const std::size_t n =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  // The source's keyframes carry their shading (KeyframeStage).
  return WarpPair::bytes_for(width, height, true) + 2 * n * sizeof(std::uint8_t) +
         visibility_probe_bytes(width, height, probe_spacing);
}

Frame derive_frame(int index, const Camera& camera, const Frame& key_a,
                   const Frame& key_b, const Tracer& tracer, const DeriveOptions& options,
                   DeriveStats* stats, DeriveWorkspace* workspace) {
  Frame frame(index, camera);
  derive_frame(key_a, key_b, tracer, frame, options, stats, workspace);
  return frame;
}

}  // namespace wt
