#include "engine/trace/tracer.hpp"

#include "budgets/memory_plan.hpp"

#include "engine/frame/subpixel_pattern.hpp"
#include "engine/texture/retexture.hpp"
#include "engine/trace/direct_light.hpp"
#include "engine/trace/embree_scene.hpp"
#include "engine/trace/indirect_light.hpp"
#include "engine/trace/integrator.hpp"
#include "engine/trace/light_cache.hpp"
#include "engine/util/build_id.hpp"
#include "engine/util/error.hpp"
#include "engine/util/parallel.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace wt {

namespace {
constexpr int kTile = kSecondaryHitTile;  // tiles handed to threads
// A frame's secondary hits (Tracer::trace): at most two a pixel in a tile; tiles traced
// in bands of this many rows while they are kept (shading_lookup.hpp).
constexpr std::size_t kTileHits = kTileSecondaryHits;
constexpr int kBandTileRows = kSecondaryHitBandTileRows;
constexpr int kBlock = 4;  // 4 x 4 pixels per 16-wide coherent packet

// The scale on which the reference compares its first samples to decide whether a pixel
// needs more: a gamma of 2 over the clamped value, a cheap stand-in for the display's
// perceptual scale (the sRGB encoding of engine/frame/display.hpp is close to it). It
// only decides where to refine; it is not the display model.
float refinement_scale(float v) { return std::sqrt(std::clamp(v, 0.0f, 1.0f)); }

struct alignas(64) Packet {
  RTCRayHit16 rh;
  int valid[16];
};

// Lane k of packet p: a ray from origin along dir, to infinity, traced where valid. An
// invalid lane holds a harmless ray as well: Embree's AVX2 build splits a 16-wide packet
// in two and asserts that every lane of a half it traverses is a valid ray.
void set_lane(Packet& p, int k, const V3f& origin, const V3f& dir, bool valid) {
  p.valid[k] = valid ? -1 : 0;
  p.rh.ray.org_x[k] = origin.x;
  p.rh.ray.org_y[k] = origin.y;
  p.rh.ray.org_z[k] = origin.z;
  p.rh.ray.dir_x[k] = dir.x;
  p.rh.ray.dir_y[k] = dir.y;
  p.rh.ray.dir_z[k] = dir.z;
  p.rh.ray.tnear[k] = 0.0f;
  p.rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
  p.rh.ray.mask[k] = 0xFFFFFFFFu;
  p.rh.ray.flags[k] = 0;
  p.rh.ray.time[k] = 0.0f;
  p.rh.ray.id[k] = static_cast<unsigned>(k);
  p.rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
  p.rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
}

// Fills a packet of up to 16 primary rays from image points; returns how many are valid.
template <class PointAt>
int fill_packet(Packet& p, const Camera& cam, int count, PointAt&& point_at) {
  const auto eye = V3f(static_cast<float>(cam.eye.x), static_cast<float>(cam.eye.y),
                       static_cast<float>(cam.eye.z));
  int n = 0;
  for (int k = 0; k < 16; ++k) {
    double u = 0, v = 0;
    const bool ok = k < count && point_at(k, u, v);
    const Imath::V3d d = cam.ray_direction(u, v);
    set_lane(
        p, k, eye,
        V3f(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)),
        ok);
    n += ok ? 1 : 0;
  }
  return n;
}

V3f lane_direction(const Packet& p, int k) {
  return V3f(p.rh.ray.dir_x[k], p.rh.ray.dir_y[k], p.rh.ray.dir_z[k]);
}

// The pixel centres of one tile where select(x, y), traced in 16-wide packets of 4 x 4
// pixels: lane(p, k, x, y) for each selected pixel's hit (or miss). Returns the rays.
template <class Select, class Lane>
std::uint64_t trace_tile_centres(RTCScene rtc, RTCIntersectContext& context,
                                 const Camera& cam, int x0, int y0, Select&& select,
                                 Lane&& lane) {
  const int w = cam.width, h = cam.height;
  Packet p;
  std::uint64_t rays = 0;
  for (int by = y0; by < std::min(h, y0 + kTile); by += kBlock)
    for (int bx = x0; bx < std::min(w, x0 + kTile); bx += kBlock) {
      const int n = fill_packet(p, cam, 16, [&](int k, double& u, double& v) {
        const int x = bx + k % kBlock, y = by + k / kBlock;
        u = x + 0.5;
        v = y + 0.5;
        return x < w && y < h && select(x, y);
      });
      if (n == 0) continue;
      rtcIntersect16(p.valid, rtc, &context, &p.rh);
      rays += static_cast<std::uint64_t>(n);
      for (int k = 0; k < 16; ++k)
        if (p.valid[k]) lane(p, k, bx + k % kBlock, by + k / kBlock);
    }
  return rays;
}

// A lane's hit with its footprint: `spacing` is the distance in pixels between the
// frame's sample positions (1 at one sample per pixel, 1 / sqrt(n) for n samples in a
// pixel).
SurfacePoint primary_hit(const Scene& scene, const Camera& cam, const Packet& p, int k,
                         float spacing, bool prefilter) {
  const V3f d = lane_direction(p, k);
  const float length = d.length();
  const V3f wi = d / length;
  SurfacePoint s = surface_at(scene, p.rh.hit.geomID[k], p.rh.hit.primID[k],
                              p.rh.hit.u[k], p.rh.hit.v[k], wi);
  const float t = p.rh.ray.tfar[k];  // the depth: the direction has camera z = 1
  const bool spawns = s.material->kind == MaterialClass::Mirror ||
                      s.material->kind == MaterialClass::Glass;
  const bool filtered = prefilter && has_albedo_detail(*s.material);
  if (!spawns && !filtered) return s;
  V3f ex, ey;
  sample_steps(cam, spacing, ex, ey);
  const Footprint f = pixel_footprint(wi, s.geometric_normal, t, ex, ey);
  if (filtered) s.footprint = f;
  // The differential of the secondary rays a mirror or glass spawns: the footprint, and
  // the change of the unit direction between neighbouring primary rays (d / |d| moves by
  // the part of d's step across the ray, over |d|).
  if (spawns)
    s.differential = {f.dpdx, f.dpdy, (ex - wi * wi.dot(ex)) / length,
                      (ey - wi * wi.dot(ey)) / length};
  return s;
}
}  // namespace

Tracer::Tracer(const Scene& scene, const TraceOptions& options, MemoryAccount* account)
    : scene_(scene), options_(options) {
  const auto start = std::chrono::steady_clock::now();
  scene.validate();
  embree_ = std::make_unique<EmbreeScene>(scene, options.threads, account);
  direct_ =
      std::make_unique<DirectLight>(scene, embree_->handle(), options.light_samples);
  if (options.secondary_light_samples != options.light_samples)
    secondary_direct_ = std::make_unique<DirectLight>(scene, embree_->handle(),
                                                      options.secondary_light_samples);
  if (!scene.texture_files.empty()) {
    TextureMapOptions maps;
    maps.cache_bytes = options.texture_cache_bytes;
    maps.threads = options.threads;
    textures_ = std::make_unique<TextureMaps>(scene.texture_files, maps);
  }
  build_indirect_light();
  integrator_ = std::make_unique<Integrator>(
      scene, embree_->handle(), *direct_,
      secondary_direct_ ? *secondary_direct_ : *direct_, *indirect_, options.max_depth,
      options.prefilter_textures, textures_.get());
  setup_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Tracer::~Tracer() = default;

void Tracer::build_indirect_light() {
  const TraceOptions& o = options_;
  LightCache* cache = o.indirect_rays > 0 ? o.light_cache : nullptr;
  auto compute = [&] {
    indirect_ = std::make_unique<IndirectLight>(
        scene_, embree_->handle(), o.indirect_rays, o.threads, textures_.get());
  };
  if (!cache) return compute();
  if (program_build_id() == "unknown") {
    // The key could not tell this build's values from another's.
    compute();
    light_cache_report_ =
        "not used: the program carries no build id (link with --build-id)";
    return;
  }
  const std::uint64_t key = light_cache_key(scene_, o.indirect_rays, textures_.get());
  const std::string where = cache->where(key);
  std::string problem;
  if (std::optional<IndirectLight::Values> kept = cache->load(key, problem)) {
    try {
      indirect_ = std::make_unique<IndirectLight>(scene_, std::move(*kept));
      light_cache_report_ = "loaded from " + where;
      return;
    } catch (const Error& e) {
      problem = "'" + where + "' does not fit the scene (" + e.what() + ")";
    }
  }
  compute();
  std::string kept_problem;
  const bool kept = cache->store(key, indirect_->values(), kept_problem);
  light_cache_report_ =
      (problem.empty() ? "" : problem + "; ") +
      (kept ? "computed, kept in " + where : "computed, not kept (" + kept_problem + ")");
}

std::int64_t texture_plan_bytes(const Scene& scene, const TraceOptions& options) {
  if (scene.texture_files.empty()) return 0;
  return static_cast<std::int64_t>(
             options.texture_cache_bytes +
             TextureMaps::overhead_bytes(scene.texture_files.size(), options.threads)) +
         kTextureLibraryBytes;
}

namespace {
std::size_t light_samples_upper_bound(const Scene& scene, const TraceOptions& options) {
  return DirectLight::bytes_upper_bound(scene, options.light_samples) +
         (options.secondary_light_samples != options.light_samples
              ? DirectLight::bytes_upper_bound(scene, options.secondary_light_samples)
              : 0);
}
}  // namespace

std::size_t Tracer::lighting_bytes_upper_bound(const Scene& scene,
                                               const TraceOptions& options) {
  return light_samples_upper_bound(scene, options) +
         (options.indirect_rays > 0 ? IndirectLight::stored_bytes(scene) : 0);
}

std::size_t Tracer::lighting_setup_bytes_upper_bound(const Scene& scene,
                                                     const TraceOptions& options) {
  return light_samples_upper_bound(scene, options) +
         (options.indirect_rays > 0
              ? IndirectLight::setup_bytes(scene, options.indirect_rays)
              : 0);
}

std::size_t Tracer::lighting_bytes() const {
  return (direct_ ? direct_->bytes() : 0) +
         (secondary_direct_ ? secondary_direct_->bytes() : 0) +
         (indirect_ ? indirect_->bytes() : 0);
}

int Tracer::light_sample_count() const { return direct_->sample_count(); }

void Tracer::unshadowed_highlights(std::uint32_t id, const V3f& p, const V3f& n,
                                   std::span<const V3f> eyes,
                                   std::span<V3f> highlights) const {
  const std::size_t count = std::min(eyes.size(), highlights.size());
  for (std::size_t k = 0; k < count; ++k) highlights[k] = V3f(0, 0, 0);
  if (id == 0 || id > scene_.objects.size() || count == 0) return;
  const Material& m = scene_.materials[scene_.objects[id - 1].material];
  if (m.kind != MaterialClass::Glossy) return;
  // Eyes on the point itself have no direction: they keep their zero.
  V3f wo[kMaxHighlightEyes];
  std::size_t slot[kMaxHighlightEyes], used = 0;
  for (std::size_t k = 0; k < count && used < kMaxHighlightEyes; ++k) {
    const V3f to_eye = eyes[k] - p;
    if (!(to_eye.length2() > 0)) continue;
    wo[used] = to_eye.normalized();
    slot[used++] = k;
  }
  V3f out[kMaxHighlightEyes];
  direct_->unshadowed_highlights(p, n, m, std::span<const V3f>(wo, used),
                                 std::span<V3f>(out, used));
  for (std::size_t j = 0; j < used; ++j) highlights[slot[j]] = out[j];
}

V3f Tracer::unshadowed_highlight(std::uint32_t id, const V3f& p, const V3f& n,
                                 const V3f& eye) const {
  V3f h;
  unshadowed_highlights(id, p, n, std::span<const V3f>(&eye, 1), std::span<V3f>(&h, 1));
  return h;
}

std::size_t Tracer::secondary_hits_trace_bytes(int width) {
  // Each tile's list at its cap and one pixel's hits past it, grown by doubling.
  return secondary_hits_band_bytes(width);
}

TraceStats Tracer::trace(Frame& frame, SecondaryHits* secondary_hits,
                         std::size_t max_secondary_hits) const {
  return run(frame, nullptr, Pass::Shade, nullptr, secondary_hits, max_secondary_hits);
}
TraceStats Tracer::trace_masked(Frame& frame, const Plane<std::uint8_t>& mask,
                                const ShadingLookup* lookup,
                                SecondaryHits* secondary_hits,
                                std::size_t max_secondary_hits) const {
  return run(frame, &mask, Pass::Shade, lookup, secondary_hits, max_secondary_hits);
}
TraceStats Tracer::trace_reference(Frame& frame) const {
  return run(frame, nullptr, Pass::Reference);
}
TraceStats Tracer::trace_gbuffer(Frame& frame) const {
  return run(frame, nullptr, Pass::GBuffer);
}

namespace {
constexpr std::size_t kPointsPerTask = 256;  // 16 packets: a task of parallel_for

// The primary rays through image points of `cam`, in coherent packets of 16, tasks of
// kPointsPerTask on `threads`: packet(p, n, first) for the packet p of points first to
// first + n - 1 (lanes 0 to n - 1, each a hit or a miss).
template <class OnPacket>
void trace_packets(RTCScene rtc, const Camera& cam, std::span<const V2d> points,
                   int threads, OnPacket&& packet) {
  const int tasks =
      static_cast<int>((points.size() + kPointsPerTask - 1) / kPointsPerTask);
  parallel_for(tasks, threads, [&](int task) {
    RTCIntersectContext coherent;
    rtcInitIntersectContext(&coherent);
    coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    Packet p;
    const std::size_t lo = static_cast<std::size_t>(task) * kPointsPerTask;
    const std::size_t hi = std::min(points.size(), lo + kPointsPerTask);
    for (std::size_t b = lo; b < hi; b += 16) {
      const int n = static_cast<int>(std::min<std::size_t>(16, hi - b));
      fill_packet(p, cam, n, [&](int k, double& u, double& v) {
        u = points[b + static_cast<std::size_t>(k)].x;
        v = points[b + static_cast<std::size_t>(k)].y;
        return true;
      });
      rtcIntersect16(p.valid, rtc, &coherent, &p.rh);
      packet(p, n, b);
    }
  });
}

// The same, lane(p, k, i) for point i, lane k of packet p.
template <class Lane>
void trace_points(RTCScene rtc, const Camera& cam, std::span<const V2d> points,
                  int threads, Lane&& lane) {
  trace_packets(rtc, cam, points, threads, [&](const Packet& p, int n, std::size_t b) {
    for (int k = 0; k < n; ++k) lane(p, k, b + static_cast<std::size_t>(k));
  });
}

PrimaryHit lane_hit(const Packet& p, int k) {
  const unsigned g = p.rh.hit.geomID[k];
  if (g == RTC_INVALID_GEOMETRY_ID) return PrimaryHit{};
  return PrimaryHit{g + 1, p.rh.ray.tfar[k], 0};
}
}  // namespace

void Tracer::intersect(const Camera& cam, std::span<const V2d> points,
                       std::span<PrimaryHit> hits) const {
  if (hits.size() < points.size())
    throw std::invalid_argument("Tracer::intersect: fewer hits than points");
  trace_points(embree_->handle(), cam, points, options_.threads,
               [&](const Packet& p, int k, std::size_t i) { hits[i] = lane_hit(p, k); });
}

namespace {
// The lanes 0 to n - 1 of a traced primary packet into hits: what each one hits, and
// where it meets a mirror or glass the end of its specular chain (bounces, the path's
// length), each bounce of the lanes still going traced as one packet (a plane mirror's
// reflected rays are as coherent as the primary ones).
void follow_chains(const Scene& scene, const Integrator& integrator, RTCScene rtc,
                   const Packet& p, int n, PrimaryHit* hits) {
  auto specular = [&](unsigned object) {
    const MaterialClass kind = scene.materials[scene.objects[object].material].kind;
    return kind == MaterialClass::Mirror || kind == MaterialClass::Glass;
  };
  // The lanes whose chains go on, and where each has got to.
  struct Chain {
    SurfacePoint s;
    V3f wi;
    float length = 0;  // metres from the eye
    int bounces = 0;
  };
  Chain chains[16];
  bool going[16] = {};
  int left = 0;
  for (int k = 0; k < n; ++k) {
    PrimaryHit& h = hits[k];
    h = lane_hit(p, k);
    if (h.id == 0 || !specular(h.id - 1)) continue;
    // The direction has camera z = 1: the depth times its length is the distance.
    const V3f d = lane_direction(p, k);
    const float length = d.length();
    Chain& c = chains[k];
    c.wi = d / length;
    c.s = surface_at(scene, h.id - 1, p.rh.hit.primID[k], p.rh.hit.u[k], p.rh.hit.v[k],
                     c.wi);
    c.length = h.depth * length;
    going[k] = true;
    ++left;
  }
  Packet q;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  while (left > 0) {
    for (int k = 0; k < 16; ++k) {
      V3f origin(0, 0, 0), dir(0, 0, 1);
      Chain& c = chains[k];
      if (going[k] && !integrator.chain_step(c.s, c.wi, c.bounces, origin, dir)) {
        // (No bounce at all, a depth limit of 0: the primary hit stays as it is.)
        if (c.bounces > 0)
          hits[k] = {c.s.object + 1, c.length, static_cast<std::uint8_t>(c.bounces)};
        going[k] = false;
        --left;
      }
      set_lane(q, k, origin, dir, going[k]);
      if (going[k]) c.wi = dir;
    }
    if (left == 0) break;
    rtcIntersect16(q.valid, rtc, &context, &q.rh);
    for (int k = 0; k < 16; ++k) {
      if (!going[k]) continue;
      Chain& c = chains[k];
      ++c.bounces;
      const unsigned g = q.rh.hit.geomID[k];
      if (g == RTC_INVALID_GEOMETRY_ID) {  // the chain leaves the scene
        hits[k] = {0, std::numeric_limits<float>::infinity(),
                   static_cast<std::uint8_t>(c.bounces)};
        going[k] = false;
        --left;
        continue;
      }
      c.length += q.rh.ray.tfar[k];  // unit direction: metres
      if (!specular(g)) {
        // The end: only its object is needed, not the point's shading frame.
        hits[k] = {g + 1, c.length, static_cast<std::uint8_t>(c.bounces)};
        going[k] = false;
        --left;
        continue;
      }
      c.s = surface_at(scene, g, q.rh.hit.primID[k], q.rh.hit.u[k], q.rh.hit.v[k], c.wi);
    }
  }
}
}  // namespace

void Tracer::visible_surfaces(const Camera& cam, std::span<const V2d> points,
                              std::span<PrimaryHit> hits) const {
  if (hits.size() < points.size())
    throw std::invalid_argument("Tracer::visible_surfaces: fewer hits than points");
  RTCScene rtc = embree_->handle();
  trace_packets(rtc, cam, points, options_.threads,
                [&](const Packet& p, int n, std::size_t b) {
                  follow_chains(scene_, *integrator_, rtc, p, n, hits.data() + b);
                });
}

void Tracer::shade(const Camera& cam, std::span<const V2d> points, float spacing,
                   std::span<V3f> colors) const {
  if (colors.size() < points.size())
    throw std::invalid_argument("Tracer::shade: fewer colours than points");
  trace_points(embree_->handle(), cam, points, options_.threads,
               [&](const Packet& p, int k, std::size_t i) {
                 V3f& c = colors[i];
                 if (p.rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
                   c = V3f(0, 0, 0);
                   return;
                 }
                 const V3f wi = lane_direction(p, k).normalized();
                 c = integrator_->shade(
                     primary_hit(scene_, cam, p, k, spacing, options_.prefilter_textures),
                     wi, 0, 1.0f);
               });
}

void Tracer::image_albedo(const Camera& cam, const Plane<std::uint32_t>& id,
                          const Plane<std::uint8_t>* skip, Plane<V3f>& albedo) const {
  const int w = cam.width, h = cam.height;
  if (id.width() != w || id.height() != h ||
      (skip && (skip->width() != w || skip->height() != h)))
    throw std::invalid_argument("Tracer::image_albedo: planes differ from the camera");
  if (albedo.width() != w || albedo.height() != h)
    albedo = Plane<V3f>(w, h, V3f(1, 1, 1));
  const RetexturedObjects retex(&scene_);
  if (!retex.any_image()) return;
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  RTCScene rtc = embree_->handle();
  parallel_for(tiles_x * tiles_y, options_.threads, [&](int tile) {
    RTCIntersectContext coherent;
    rtcInitIntersectContext(&coherent);
    coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
    trace_tile_centres(
        rtc, coherent, cam, x0, y0,
        [&](int x, int y) {
          return retex.image(id(x, y)) && (!skip || (*skip)(x, y) == 0);
        },
        [&](const Packet& p, int k, int x, int y) {
          if (p.rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
            const Material& m = scene_.materials[scene_.objects[id(x, y) - 1].material];
            albedo(x, y) =
                m.diffuse *
                (textures_ ? textures_->mean(static_cast<std::size_t>(m.diffuse_map))
                           : V3f(1, 1, 1));
            return;
          }
          SurfacePoint s =
              primary_hit(scene_, cam, p, k, 1.0f, options_.prefilter_textures);
          // As trace() gives it: a pattern from the G-buffer's functions, else Kd or the
          // map.
          albedo(x, y) =
              s.material->pattern != Pattern::None
                  ? primary_albedo(*s.material, cam, x + 0.5, y + 0.5, p.rh.ray.tfar[k],
                                   s.shading_normal, options_.prefilter_textures)
                  : integrator_->albedo(s);
        });
  });
}

TraceStats Tracer::run(Frame& frame, const Plane<std::uint8_t>* mask, Pass pass,
                       const ShadingLookup* lookup, SecondaryHits* secondary_hits,
                       std::size_t max_secondary_hits) const {
  const Camera& cam = frame.camera;
  const int w = cam.width, h = cam.height;
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  std::atomic<std::uint64_t> rays{0}, pixels{0};
  RTCScene rtc = embree_->handle();
  // Each tile's secondary hits apart (at most kTileHits), joined in tile order: the same
  // list for any number of threads. Traced in bands of tile rows, each band's joined
  // before the next, so that no more than a band's are held apart; once the list is full
  // the rest record none.
  const bool recording = secondary_hits != nullptr;
  std::vector<SecondaryHits> tile_hits(recording ? tiles_x * kBandTileRows : 0);
  bool full = recording && max_secondary_hits == 0;
  int band_first_tile = 0;

  auto store_gbuffer = [&](const Packet& p, int k, int x, int y) -> bool {
    const unsigned g = p.rh.hit.geomID[k];
    frame.traced(x, y) = 1;
    if (g == RTC_INVALID_GEOMETRY_ID) {
      frame.color(x, y) = V3f(0, 0, 0);
      frame.depth(x, y) = std::numeric_limits<float>::infinity();
      frame.id(x, y) = 0;
      frame.material(x, y) = 0;
      frame.normal(x, y) = V3f(0, 0, 0);
      return false;
    }
    // The ray direction has camera-space z = 1, so the hit distance is the depth.
    frame.depth(x, y) = p.rh.ray.tfar[k];
    frame.id(x, y) = g + 1;
    frame.material(x, y) =
        static_cast<std::uint8_t>(scene_.materials[scene_.objects[g].material].kind);
    return true;
  };
  auto shade_lane = [&](const Packet& p, int k, float spacing) -> V3f {
    if (p.rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) return V3f(0, 0, 0);
    const V3f wi = lane_direction(p, k).normalized();
    return integrator_->shade(
        primary_hit(scene_, cam, p, k, spacing, options_.prefilter_textures), wi, 0,
        1.0f);
  };

  auto trace_tile = [&](int tile) {
    RTCIntersectContext coherent;
    rtcInitIntersectContext(&coherent);
    coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    Packet p;
    const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
    SecondaryHits* kept =
        recording && !full ? &tile_hits[static_cast<std::size_t>(tile - band_first_tile)]
                           : nullptr;
    std::uint64_t tile_rays = 0, tile_pixels = 0;
    if (pass != Pass::Reference) {
      tile_rays = trace_tile_centres(
          rtc, coherent, cam, x0, y0,
          [&](int x, int y) { return !mask || (*mask)(x, y) != 0; },
          [&](const Packet& hits, int k, int x, int y) {
            ++tile_pixels;
            if (!store_gbuffer(hits, k, x, y)) return;
            const V3f wi = lane_direction(hits, k).normalized();
            SurfacePoint s =
                primary_hit(scene_, cam, hits, k, 1.0f, options_.prefilter_textures);
            frame.normal(x, y) = s.shading_normal;
            // A pixel's pattern as the warp re-textures it: from its G-buffer alone.
            if (s.material->pattern != Pattern::None) {
              s.albedo =
                  primary_albedo(*s.material, cam, x + 0.5, y + 0.5, frame.depth(x, y),
                                 s.shading_normal, options_.prefilter_textures);
              s.has_albedo = true;
            }
            if (pass == Pass::Shade) {
              // A diffuse point whose shading a frame traced nearby holds (a derived
              // frame's edge or hole that its keyframes' pixels show, or that its
              // segment's middle frame traced): no shadow rays.
              if (lookup && s.material->kind == MaterialClass::Diffuse) {
                const float footprint = footprint_size(primary_footprint(
                    cam, wi, s.shading_normal, frame.depth(x, y), 1.0f));
                V3f shading;
                bool times_albedo = true;
                if (lookup->primary(frame.id(x, y), s.position, s.shading_normal,
                                    footprint, shading, times_albedo)) {
                  frame.color(x, y) =
                      times_albedo
                          ? (s.has_albedo ? s.albedo : integrator_->albedo(s)) * shading
                          : shading;
                  return;
                }
              }
              frame.color(x, y) = integrator_->shade(s, wi, 0, 1.0f, lookup, kept);
              if (kept && kept->size() > kTileHits) kept->resize(kTileHits);
            }
          });
    } else {
      const SubpixelPattern& sp = reference_subpixel_pattern();
      const int first = std::clamp(options_.reference_min_samples, 1, 15);
      const int all = std::clamp(options_.reference_max_samples, first, 16);
      // Each sample's share of the pixel sets its footprint (the first samples keep
      // theirs when the pixel is refined: the average then blurs a little more than the
      // full set).
      const float first_spacing = 1.0f / std::sqrt(static_cast<float>(first));
      const float all_spacing = 1.0f / std::sqrt(static_cast<float>(all));
      for (int y = y0; y < std::min(h, y0 + kTile); ++y)
        for (int x = x0; x < std::min(w, x0 + kTile); ++x) {
          // Lane 0: the pixel centre (G-buffer only); lanes 1..first: the first samples.
          fill_packet(p, cam, first + 1, [&](int k, double& u, double& v) {
            const Imath::V2f o = k == 0 ? Imath::V2f(0.5f, 0.5f)
                                        : sp.offsets[static_cast<std::size_t>(k - 1)];
            u = static_cast<double>(x) + static_cast<double>(o.x);
            v = static_cast<double>(y) + static_cast<double>(o.y);
            return true;
          });
          rtcIntersect16(p.valid, rtc, &coherent, &p.rh);
          tile_rays += static_cast<std::uint64_t>(first + 1);
          ++tile_pixels;
          if (store_gbuffer(p, 0, x, y)) {
            const V3f wi = lane_direction(p, 0).normalized();
            frame.normal(x, y) =
                surface_at(scene_, p.rh.hit.geomID[0], p.rh.hit.primID[0], p.rh.hit.u[0],
                           p.rh.hit.v[0], wi)
                    .shading_normal;
          }
          V3f sum(0, 0, 0), lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
          for (int k = 1; k <= first; ++k) {
            const V3f c = shade_lane(p, k, first_spacing);
            sum += c;
            const V3f d(refinement_scale(c.x), refinement_scale(c.y),
                        refinement_scale(c.z));
            lo = V3f(std::min(lo.x, d.x), std::min(lo.y, d.y), std::min(lo.z, d.z));
            hi = V3f(std::max(hi.x, d.x), std::max(hi.y, d.y), std::max(hi.z, d.z));
          }
          int taken = first;
          const V3f range = hi - lo;
          if (all > first &&
              std::max({range.x, range.y, range.z}) > options_.reference_contrast) {
            const int more = all - first;
            fill_packet(p, cam, more, [&](int k, double& u, double& v) {
              const Imath::V2f o = sp.offsets[static_cast<std::size_t>(first + k)];
              u = static_cast<double>(x) + static_cast<double>(o.x);
              v = static_cast<double>(y) + static_cast<double>(o.y);
              return true;
            });
            rtcIntersect16(p.valid, rtc, &coherent, &p.rh);
            tile_rays += static_cast<std::uint64_t>(more);
            for (int k = 0; k < more; ++k) sum += shade_lane(p, k, all_spacing);
            taken = all;
          }
          frame.color(x, y) = sum / static_cast<float>(taken);
        }
    }
    rays += tile_rays;
    pixels += tile_pixels;
  };
  if (!recording) {
    parallel_for(tiles_x * tiles_y, options_.threads, trace_tile);
    return {rays.load(), pixels.load()};
  }
  SecondaryHits all;
  for (int row = 0; row < tiles_y; row += kBandTileRows) {
    band_first_tile = row * tiles_x;
    const int band = std::min(kBandTileRows, tiles_y - row) * tiles_x;
    parallel_for(band, options_.threads, [&](int k) { trace_tile(band_first_tile + k); });
    for (int k = 0; k < band; ++k) {
      SecondaryHits& t = tile_hits[static_cast<std::size_t>(k)];
      const std::size_t room = max_secondary_hits - all.size();
      all.insert(all.end(), t.begin(),
                 t.begin() + static_cast<std::ptrdiff_t>(std::min(room, t.size())));
      t.clear();
    }
    full = all.size() >= max_secondary_hits;
  }
  *secondary_hits = std::move(all);
  return {rays.load(), pixels.load()};
}

}  // namespace wt
