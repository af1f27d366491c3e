#pragma once
// The ray tracer the method competes with and relies on: whole keyframes, or only the
// pixels of a mask (holes, re-traced objects), at one sample per pixel; or a whole frame
// with adaptive supersampling (the reference). Fills colour and the G-buffer.
#include "engine/frame/frame.hpp"
#include "engine/frame/primary_hit.hpp"
#include "engine/scene/scene.hpp"
#include "engine/trace/shading_lookup.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>

namespace wt {

class MemoryAccount;
class EmbreeScene;
class DirectLight;
class IndirectLight;
class LightCache;
class Integrator;
class TextureMaps;

struct TraceOptions {
  int threads = 0;         // 0 = all cores
  int max_depth = 6;       // mirror / glass recursion
  int light_samples = 64;  // shadow rays per shading point, over all emitters
  // Shadow rays at the hits of mirror and glass rays (depth >= 1): a reflection or a
  // refraction shows its surfaces' soft shadows through one more interface, where a
  // quarter of the samples is not seen (measured: README, issue 19), and those hits are
  // most of a re-traced pixel's cost. Equal to light_samples: one set for all.
  int secondary_light_samples = 16;
  int indirect_rays = 64;  // per vertex, for the precomputed indirect light; 0 = off
  int reference_min_samples = 4;   // adaptive supersampling: first pass
  int reference_max_samples = 16;  // where the first pass disagrees
  float reference_contrast =
      1.0f / 32.0f;  // disagreement on the display scale that refines
  // Procedural patterns averaged over each sample's footprint (ray differentials, also
  // through mirrors and glass); false: point-sampled, as a renderer without texture
  // filtering (they alias).
  bool prefilter_textures = true;
  // The cap of the texture maps' tile cache (budgets/ sizes it; the images do not change
  // with it, only how often tiles are re-read).
  std::size_t texture_cache_bytes = std::size_t{64} << 20;
  // Where the indirect light is kept between runs (null: computed every time). The
  // tracer loads it when kept for this scene, else computes and keeps it.
  LightCache* light_cache = nullptr;
};

struct TraceStats {
  std::uint64_t primary_rays = 0;
  std::uint64_t pixels = 0;
};

// What the tracer's texture maps hold for `scene`: the tile cache at its cap and the
// texture system's tables; 0 without texture maps.
std::int64_t texture_plan_bytes(const Scene& scene, const TraceOptions& options);

class Tracer {
 public:
  Tracer(const Scene& scene, const TraceOptions& options,
         MemoryAccount* account = nullptr);
  ~Tracer();

  // One sample per pixel through its centre, every pixel. secondary_hits (may be null):
  // the diffuse hits its mirror and glass rays shaded, the first max_secondary_hits in
  // tile order (a keyframe's, for its derived frames: KeyframeReflections).
  TraceStats trace(Frame& frame, SecondaryHits* secondary_hits = nullptr,
                   std::size_t max_secondary_hits = SIZE_MAX) const;
  // What such a trace of a `width`-wide frame holds besides the list: the hits of a band
  // of tiles before they join it.
  static std::size_t secondary_hits_trace_bytes(int width);
  // Only where mask != 0; other pixels are left as they are. lookup (may be null): the
  // shading of diffuse points that mirror and glass rays hit, where it has them
  // (derived frames: their keyframes', engine/warp/keyframe_shading.hpp).
  // secondary_hits (may be null): as trace()'s, the diffuse hits its mirror and glass
  // rays shaded (not those the lookup gave), the first max_secondary_hits.
  TraceStats trace_masked(Frame& frame, const Plane<std::uint8_t>& mask,
                          const ShadingLookup* lookup = nullptr,
                          SecondaryHits* secondary_hits = nullptr,
                          std::size_t max_secondary_hits = 0) const;
  // Adaptive supersampling; the G-buffer comes from the pixel centre.
  TraceStats trace_reference(Frame& frame) const;
  // Primary rays only: depth, id, material and normal, no shading (colour left as is).
  TraceStats trace_gbuffer(Frame& frame) const;
  // Primary rays through image points of `camera` (pixel units; a pixel centre is
  // x + 0.5): hits[i] for points[i], in coherent packets of 16. No shading.
  void intersect(const Camera& camera, std::span<const V2d> points,
                 std::span<PrimaryHit> hits) const;
  // The same, followed through mirrors and glass to the surface at the end of each
  // specular chain (Integrator::chain_end): what a pixel shows there, for the
  // antialiasing of edges seen in a mirror or through a lens. Points that hit no mirror
  // or glass get intersect()'s hits.
  void visible_surfaces(const Camera& camera, std::span<const V2d> points,
                        std::span<PrimaryHit> hits) const;
  // Radiance along the primary rays through image points, shaded as a pixel of trace():
  // patterns filtered over a sample footprint of `spacing` pixels.
  void shade(const Camera& camera, std::span<const V2d> points, float spacing,
             std::span<V3f> colors) const;
  // The diffuse albedo trace() gives the pixels of `camera` whose object in `id` has an
  // image texture map and whose `skip` (may be null) is 0: a primary ray through each
  // centre (the albedo of what it hits; a miss: the map's mean times Kd). Other pixels
  // of `albedo` (resized to the camera's size if it differs) are left as they are.
  void image_albedo(const Camera& camera, const Plane<std::uint32_t>& id,
                    const Plane<std::uint8_t>* skip, Plane<V3f>& albedo) const;

  // The direct light's highlight that object `id` (1-based; 0 or a material that is not
  // glossy: none) shows at world point p with shading normal n toward the eye point, as
  // a pixel of trace() would with no shadows.
  V3f unshadowed_highlight(std::uint32_t id, const V3f& p, const V3f& n,
                           const V3f& eye) const;
  // The same toward several eye points at once (at most kMaxHighlightEyes), one pass over
  // the light samples; highlights as many as eyes.
  static constexpr std::size_t kMaxHighlightEyes = 4;
  void unshadowed_highlights(std::uint32_t id, const V3f& p, const V3f& n,
                             std::span<const V3f> eyes, std::span<V3f> highlights) const;

  const Scene& scene() const { return scene_; }
  const TraceOptions& options() const { return options_; }
  const EmbreeScene& embree() const { return *embree_; }
  double setup_seconds() const { return setup_seconds_; }
  int light_sample_count() const;
  const IndirectLight& indirect_light() const { return *indirect_; }
  // What the light cache did (TraceOptions::light_cache): "loaded from F", "computed,
  // kept in F", and why a kept file was not used or a new one not kept; empty without
  // a cache.
  const std::string& light_cache_report() const { return light_cache_report_; }
  const TextureMaps* texture_maps() const { return textures_.get(); }
  // The bytes of the light samples and the indirect light store (the BVH is counted
  // through Embree's memory monitor).
  std::size_t lighting_bytes() const;
  // What the lighting keeps for `scene` once built, and what its set-up may hold at
  // its peak (the kept part included), known before the build.
  static std::size_t lighting_bytes_upper_bound(const Scene& scene,
                                                const TraceOptions& options);
  static std::size_t lighting_setup_bytes_upper_bound(const Scene& scene,
                                                      const TraceOptions& options);

 private:
  enum class Pass { Shade, Reference, GBuffer };
  TraceStats run(Frame& frame, const Plane<std::uint8_t>* mask, Pass pass,
                 const ShadingLookup* lookup = nullptr,
                 SecondaryHits* secondary_hits = nullptr,
                 std::size_t max_secondary_hits = 0) const;

  const Scene& scene_;
  TraceOptions options_;
  std::unique_ptr<EmbreeScene> embree_;
  std::unique_ptr<DirectLight> direct_;
  std::unique_ptr<DirectLight> secondary_direct_;  // null: direct_ serves every depth
  std::unique_ptr<TextureMaps> textures_;          // null: the scene has none
  std::unique_ptr<IndirectLight> indirect_;
  std::unique_ptr<Integrator> integrator_;
  void build_indirect_light();  // computed, or loaded from options_.light_cache
  double setup_seconds_ = 0;
  std::string light_cache_report_;
};

}  // namespace wt
