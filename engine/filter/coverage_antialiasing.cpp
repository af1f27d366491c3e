#include "engine/filter/coverage_antialiasing.hpp"

#include "engine/frame/bilinear_corners.hpp"
#include "engine/frame/surface_match.hpp"
#include "engine/util/error.hpp"
#include "engine/util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace wt {

namespace {

constexpr int kRooks = 4;
// Rows resolved at a time: bounds the buffers. 32 rows up to 640 pixels wide, fewer
// wider (about as many pixels: 10 rows at 1920, 5 at 3840).
constexpr int kBandRows = 32, kBandPixels = 640 * kBandRows;
int band_rows(int width) {
  return std::clamp(kBandPixels / std::max(width, 1), 1, kBandRows);
}
constexpr int kLookup = 2;  // the nearest same-surface pixel within a 5 x 5
struct Band {
  std::vector<V2d> points;
  std::vector<PrimaryHit> hits;         // kRooks per silhouette of the band
  std::vector<int> silhouettes;         // pixels of the band (index in the band)
  std::vector<int> counts;              // samples of each: the rooks, or all
  std::vector<std::size_t> first_more;  // where each one's other samples start
  std::vector<V2d> more_points;         // samples - kRooks per pixel whose rooks disagree
  std::vector<std::uint8_t> more_of;    // 1: the point's pixel centre is chained
  std::vector<PrimaryHit> more_hits;
  std::vector<V3f> colors;           // samples per silhouette
  std::vector<std::uint8_t> shaded;  // 1: the colour is to be shaded
};

// What a pixel centre shows: the frame's surface, or on a mirror or glass the surface its
// specular chain ends on (bounces > 0), with the depth change per pixel of that surface.
struct Seen {
  std::uint32_t id;
  float depth, slope;
  std::uint8_t bounces;
  bool holds(const PrimaryHit& hit, float tolerance, float reach) const {
    return on_surface(id, depth, slope, hit, tolerance, reach, bounces);
  }
};

bool reflects(std::uint8_t material) {
  const auto kind = static_cast<MaterialClass>(material);
  return kind == MaterialClass::Mirror || kind == MaterialClass::Glass;
}

// Points traced through mirrors and glass at a time: bounds the buffers of a batch.
constexpr std::size_t kChainBatch = 4096;

// A pixel's state in the detection.
constexpr std::uint8_t kQueued = 1;      // its rooks are (to be) traced
constexpr std::uint8_t kSilhouette = 2;  // a rook leaves its centre's surface
constexpr std::uint8_t kSeed = 4;        // queued first: next to another surface
constexpr std::uint8_t kProbe = 8;       // to be probed

// The rook a pixel probes, or -1 for none. (x + 2 y) mod 5 runs through all five values
// along every row, column, diagonal and anti-diagonal (its steps 1, 2, 3 and -1 along
// them are prime to 5), so each of those lines probes all four rooks within five pixels:
// a line thinner than a pixel in such a direction meets a probe on its side of the
// pixel centres. (No 4 x 4 table can do that for both diagonals.) The fifth value probes
// nothing: 0.8 rays a pixel.
int probe_rook(int x, int y) {
  const int k = (x + 2 * y) % 5;
  return k < 4 ? k : -1;
}

// The chain ends of a frame's mirror and glass pixel centres; slope(): per axis the
// smaller difference to a neighbour whose chain ends on the same surface (as
// surface_slope does for the frame's own surfaces).
struct ChainEnds {
  Plane<PrimaryHit> end;
  bool empty() const { return end.empty(); }
  float slope(int x, int y) const {
    const int w = end.width(), h = end.height();
    const PrimaryHit& e = end(x, y);
    if (e.bounces == 0 || is_background(e.depth)) return 0.0f;
    constexpr float kInf = std::numeric_limits<float>::infinity();
    auto axis = [&](int dx, int dy) {
      float best = kInf;
      for (int s : {-1, 1}) {
        const int xx = x + s * dx, yy = y + s * dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        const PrimaryHit& o = end(xx, yy);
        if (o.id != e.id || o.bounces != e.bounces || is_background(o.depth)) continue;
        best = std::min(best, std::abs(o.depth - e.depth));
      }
      return best < kInf ? best : 0.0f;
    };
    return axis(1, 0) + axis(0, 1);
  }
};

ChainEnds chain_ends(const Frame& f, const CoverageSampler& sampler,
                     const Plane<std::uint8_t>* skip, std::size_t& rays) {
  const int w = f.width(), h = f.height();
  ChainEnds c;
  bool any = false;
  for (std::size_t i = 0; i < f.material.size() && !any; ++i)
    any = reflects(f.material[i]) && !(skip && (*skip)[i]);
  if (!any) return c;
  c.end = Plane<PrimaryHit>(w, h);
  std::vector<V2d> points;
  std::vector<std::size_t> where;
  std::vector<PrimaryHit> hits;
  auto flush = [&] {
    hits.resize(points.size());
    if (!points.empty()) sampler.visible(f.camera, points, hits);
    rays += points.size();
    for (std::size_t k = 0; k < where.size(); ++k) c.end[where[k]] = hits[k];
    points.clear();
    where.clear();
  };
  for (std::size_t i = 0; i < f.material.size(); ++i) {
    if (!reflects(f.material[i]) || (skip && (*skip)[i])) continue;
    points.emplace_back(static_cast<double>(i % static_cast<std::size_t>(w)) + 0.5,
                        static_cast<double>(i / static_cast<std::size_t>(w)) + 0.5);
    where.push_back(i);
    if (points.size() == kChainBatch) flush();
  }
  flush();
  return c;
}

}  // namespace

std::size_t coverage_working_set_bytes(int width, int height, int colors) {
  const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) *
                        static_cast<std::size_t>(band_rows(width));
  constexpr std::size_t kMax = 16;
  // The surface slopes of a band's pixels and of the kLookup rows on either side.
  const std::size_t band_slopes =
      static_cast<std::size_t>(std::max(width, 0)) *
      static_cast<std::size_t>(band_rows(width) + 2 * kLookup) * sizeof(float);
  // Rook points and hits of a band's silhouettes; for every pixel of a band at most: the
  // other samples' points and hits, a colour and a flag per sample, its index and
  // count, and every sample to be shaded (its point, slot and colour).
  const std::size_t c = static_cast<std::size_t>(std::max(colors, 1));
  // The chain ends of every pixel centre; a batch of chains in flight (point, slot and
  // hit) and each other sample's flag.
  const std::size_t chains =
      static_cast<std::size_t>(std::max(width, 0)) *
          static_cast<std::size_t>(std::max(height, 0)) * sizeof(PrimaryHit) +
      kChainBatch * (sizeof(V2d) + sizeof(std::size_t) + sizeof(PrimaryHit)) +
      n * (kMax - kRooks);
  // The detection: a state per pixel and the queue of pixels to ask (each pixel at most
  // once), a batch of probes (point, pixel, hit) and of rooks (the pixels, their points
  // and hits).
  const std::size_t pixels = static_cast<std::size_t>(std::max(width, 0)) *
                             static_cast<std::size_t>(std::max(height, 0));
  const std::size_t detection =
      pixels * (1 + sizeof(int)) +
      kChainBatch * (sizeof(V2d) + sizeof(int) + sizeof(PrimaryHit)) +
      kChainBatch / kRooks * sizeof(int) +
      kChainBatch * (sizeof(V2d) + sizeof(PrimaryHit));
  return detection + chains + band_slopes +
         n * (kRooks * (sizeof(V2d) + sizeof(PrimaryHit))) +
         n * ((kMax - kRooks) * (sizeof(V2d) + sizeof(PrimaryHit)) +
              kMax * (c * sizeof(V3f) + 1) + 2 * sizeof(int) + sizeof(std::size_t)) +
         n * kMax * (sizeof(V2d) + sizeof(std::size_t) + sizeof(V3f));
}

void coverage_antialias(const Frame& f, const CoverageSampler& sampler,
                        const CoverageOptions& options, Plane<V3f>& out,
                        CoverageStats* stats, const Plane<std::uint8_t>* skip) {
  const Plane<V3f>* in[] = {&f.color};
  Plane<V3f>* outs[] = {&out};
  coverage_antialias(f, in, sampler, options, outs, stats, skip);
}

void coverage_antialias(const Frame& f, std::span<const Plane<V3f>* const> inputs,
                        const CoverageSampler& sampler, const CoverageOptions& options,
                        std::span<Plane<V3f>* const> outputs, CoverageStats* stats,
                        const Plane<std::uint8_t>* skip) {
  const int w = f.width(), h = f.height();
  auto fits = [&](const auto& p) { return p.width() == w && p.height() == h; };
  if (w < 1 || h < 1 || !fits(f.depth) || !fits(f.id))
    throw Error("coverage antialiasing: frame " + std::to_string(f.index) +
                " has planes of another size than its camera");
  if (inputs.empty() || inputs.size() != outputs.size())
    throw Error("coverage antialiasing: as many outputs as colour planes are needed");
  for (const Plane<V3f>* c : inputs)
    if (!c || !fits(*c))
      throw Error("coverage antialiasing: frame " + std::to_string(f.index) +
                  " has planes of another size than its camera");
  for (std::size_t c = 0; c < outputs.size(); ++c)
    for (std::size_t d = 0; d < inputs.size(); ++d)
      if (!outputs[c] || outputs[c] == inputs[d])
        throw Error("coverage antialiasing: an output is missing or is an input");
  const std::size_t nc = inputs.size();
  const int samples = options.samples;
  if (sampler.offsets.size() < kRooks || samples < kRooks ||
      static_cast<std::size_t>(samples) > sampler.offsets.size() || samples > 16)
    throw Error(
        "coverage antialiasing: samples must be 4 to 16 and no more than the "
        "sampler's offsets (got " +
        std::to_string(samples) + ")");
  if (!(options.depth_tolerance >= 0.0f) || !std::isfinite(options.depth_tolerance))
    throw Error("coverage antialiasing: depth_tolerance must be finite and >= 0");
  if (skip && (skip->width() != w || skip->height() != h))
    throw Error("coverage antialiasing: the skip mask differs from the frame's size");
  if (static_cast<std::int64_t>(w) * h > std::numeric_limits<int>::max())
    throw Error("coverage antialiasing: frame " + std::to_string(f.index) +
                " has more pixels than it can index");
  if (!sampler.intersect || !sampler.shade)
    throw Error("coverage antialiasing: the sampler has no tracer");
  const bool chains = static_cast<bool>(sampler.visible);
  if (chains && !fits(f.material))
    throw Error("coverage antialiasing: frame " + std::to_string(f.index) +
                " has planes of another size than its camera");
  for (std::size_t c = 0; c < nc; ++c) *outputs[c] = *inputs[c];
  CoverageStats local;
  CoverageStats& st = stats ? *stats : local;
  st = CoverageStats{};
  const float tol = options.depth_tolerance;
  const int threads = std::max(1, options.threads);
  // f(k) for k in [0, n) on the threads, in blocks of 256 items (each writes only its
  // own outputs).
  auto in_blocks = [&](std::size_t n, auto&& fk) {
    constexpr std::size_t kBlock = 256;
    parallel_for(static_cast<int>((n + kBlock - 1) / kBlock), threads, [&](int t) {
      const std::size_t lo = kBlock * static_cast<std::size_t>(t),
                        hi = std::min(n, lo + kBlock);
      for (std::size_t k = lo; k < hi; ++k) fk(k);
    });
  };
  const std::size_t extra = static_cast<std::size_t>(samples - kRooks);
  Band b;
  const ChainEnds ends = chains ? chain_ends(f, sampler, skip, st.rays) : ChainEnds{};
  auto chained = [&](int x, int y) {
    return !ends.empty() && ends.end(x, y).bounces > 0;
  };
  // The centres' surface slopes of the band being resolved and the kLookup rows around
  // it, once: each sub-sample asks for those of the centres around it (every call
  // computed them again: a fifth of the resolve's own time). Elsewhere computed.
  std::vector<float> band_slopes;
  int slopes_y0 = 0, slopes_y1 = 0;  // the rows band_slopes holds
  auto slope_at = [&](int x, int y) {
    return y >= slopes_y0 && y < slopes_y1
               ? band_slopes[static_cast<std::size_t>(y - slopes_y0) *
                                 static_cast<std::size_t>(w) +
                             static_cast<std::size_t>(x)]
               : surface_slope(f, x, y);
  };
  // What the centre of (x, y) shows directly, and what it shows at the end of its chain
  // where it is a mirror or glass (else the same).
  auto direct = [&](int x, int y) {
    return Seen{f.id(x, y), f.depth(x, y), slope_at(x, y), 0};
  };
  auto seen = [&](int x, int y) {
    if (!chained(x, y)) return direct(x, y);
    const PrimaryHit& e = ends.end(x, y);
    return Seen{e.id, e.depth, ends.slope(x, y), e.bounces};
  };
  // Whether a chained centre's neighbours show another surface at the ends of their
  // chains (or are not chained: the mirror's outline). Inside a mirror only such pixels
  // are candidates: every mirror pixel's four rook chains measured no better (0.815 %
  // above 1 JND against 0.815 %, every 10th frame of the atrium at 320x240) for what
  // the centres' chains already show.
  // Whether any of the 8 neighbours q of (x, y) in the image has leaves(q).
  auto any_neighbour = [&](int x, int y, auto&& leaves) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
        if (leaves(qx, qy)) return true;
      }
    return false;
  };
  auto chain_edge = [&](int x, int y) {
    const Seen c = seen(x, y);
    return any_neighbour(x, y, [&](int qx, int qy) {
      return !chained(qx, qy) || !c.holds(ends.end(qx, qy), tol, 1.5f);
    });
  };
  // Whether a direct pixel's neighbours' centres show another surface than its own
  // (on_surface at a reach of 1.5 pixels, written out over the rows: every pixel of the
  // frame asks).
  auto centre_edge = [&](int x, int y) {
    const std::uint32_t id = f.id(x, y);
    const float d = f.depth(x, y);
    const bool background = is_background(d);
    const float reach = tol * d + surface_slope(f, x, y) * 1.5f;
    const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, w - 1);
    for (int qy = std::max(y - 1, 0); qy <= std::min(y + 1, h - 1); ++qy) {
      const std::uint32_t* ids = &f.id(0, qy);
      const float* depths = &f.depth(0, qy);
      for (int qx = x0; qx <= x1; ++qx) {
        if (qx == x && qy == y) continue;  // the neighbours only
        if (ids[qx] != id) return true;
        const float dq = depths[qx];
        if (background || is_background(dq)) {
          if (background != is_background(dq)) return true;
        } else if (!(std::abs(dq - d) <= reach)) {
          return true;
        }
      }
    }
    return false;
  };
  // The sub-samples of a pixel whose centre is chained are followed through mirrors and
  // glass; the others are primary hits (a rook of the mirror's frame that lands on the
  // mirror takes a mirror pixel's colour, as a direct hit). of_chained(k): point k's.
  std::vector<V2d> split_points;
  std::vector<std::size_t> split_where;
  std::vector<PrimaryHit> split_hits;
  auto trace = [&](std::span<const V2d> points, std::span<PrimaryHit> hits,
                   auto&& of_chained) {
    if (points.empty()) return;
    if (ends.empty()) {
      sampler.intersect(f.camera, points, hits);
      return;
    }
    // The points of each kind in batches, each traced once.
    for (const bool through : {false, true}) {
      const auto& trace_of = through ? sampler.visible : sampler.intersect;
      auto flush = [&] {
        split_hits.resize(split_points.size());
        if (!split_points.empty()) trace_of(f.camera, split_points, split_hits);
        for (std::size_t k = 0; k < split_where.size(); ++k)
          hits[split_where[k]] = split_hits[k];
        split_points.clear();
        split_where.clear();
      };
      for (std::size_t k = 0; k < points.size(); ++k)
        if (static_cast<bool>(of_chained(k)) == through) {
          split_points.push_back(points[k]);
          split_where.push_back(k);
          if (split_points.size() == kChainBatch) flush();
        }
      flush();
    }
  };

  // 1. Detection, over the whole frame: the pixels whose rooks leave their centre's
  // surface (a rook pattern of the reference's sub-pixel positions). A pixel's verdict
  // depends on its own rooks only; which pixels are asked depends on the mode.
  Plane<std::uint8_t> state(w, h);
  std::vector<int> queue;  // pixels whose rooks are to be traced, in the order queued
  queue.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));  // each once
  auto eligible = [&](int x, int y) {
    if (skip && (*skip)(x, y)) return false;
    return !chained(x, y) || chain_edge(x, y);
  };
  auto enqueue = [&](int x, int y) {
    std::uint8_t& s = state(x, y);
    if (s & kQueued) return;
    s |= kQueued;
    queue.push_back(y * w + x);
  };
  auto rook_point = [&](int x, int y, int k) {
    return V2d(x + static_cast<double>(sampler.offsets[static_cast<std::size_t>(k)].x),
               y + static_cast<double>(sampler.offsets[static_cast<std::size_t>(k)].y));
  };
  if (options.detection == CoverageDetection::Rooks) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (eligible(x, y)) enqueue(x, y);
  } else {
    // Seeds: a pixel whose neighbours' centres show another surface (a mirror pixel is
    // eligible only so: chain_edge), or whose probe (one rook, a different one from
    // pixel to pixel along rows, columns and diagonals) does. Each row is judged on its
    // own (in parallel); the queue takes them in raster order.
    const bool probing = options.detection == CoverageDetection::Probes;
    parallel_for(h, threads, [&](int y) {
      for (int x = 0; x < w; ++x) {
        if (!eligible(x, y)) continue;
        if (chained(x, y) || centre_edge(x, y))
          state(x, y) |= kSeed;
        else if (probing && probe_rook(x, y) >= 0)
          state(x, y) |= kProbe;
      }
    });
    std::vector<V2d> probe_points;
    std::vector<int> probe_pixels;
    std::vector<PrimaryHit> probe_hits;
    std::vector<std::uint8_t> probe_off;
    auto flush_probes = [&] {
      const std::size_t n = probe_points.size();
      probe_hits.resize(n);
      probe_off.assign(n, 0);
      if (n > 0) sampler.intersect(f.camera, probe_points, probe_hits);
      st.rays += n;
      st.probes += n;
      in_blocks(n, [&](std::size_t k) {
        const int x = probe_pixels[k] % w, y = probe_pixels[k] / w;
        probe_off[k] = direct(x, y).holds(probe_hits[k], tol, 1.0f) ? 0 : 1;
      });
      for (std::size_t k = 0; k < n; ++k)
        if (probe_off[k]) enqueue(probe_pixels[k] % w, probe_pixels[k] / w);
      probe_points.clear();
      probe_pixels.clear();
    };
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::uint8_t s = state(x, y);
        if (s & kSeed) {
          enqueue(x, y);
        } else if (s & kProbe) {
          probe_points.push_back(rook_point(x, y, probe_rook(x, y)));
          probe_pixels.push_back(y * w + x);
          if (probe_points.size() == kChainBatch) flush_probes();
        }
      }
    flush_probes();
  }
  // The queue in batches; a silhouette found while growing queues its neighbours, so
  // that a feature thinner than a pixel is followed from where a seed found it. The set
  // of pixels asked is the closure of the seeds (unique): the same for any batching.
  const bool grow = options.detection != CoverageDetection::Rooks;
  std::vector<V2d> rook_points;
  std::vector<PrimaryHit> rook_hits;
  std::vector<int> batch;
  for (std::size_t head = 0; head < queue.size();) {
    const std::size_t end = std::min(queue.size(), head + kChainBatch / kRooks);
    batch.assign(queue.begin() + static_cast<std::ptrdiff_t>(head),
                 queue.begin() + static_cast<std::ptrdiff_t>(end));
    head = end;
    rook_points.resize(batch.size() * kRooks);
    rook_hits.resize(batch.size() * kRooks);
    for (std::size_t c = 0; c < batch.size(); ++c)
      for (int k = 0; k < kRooks; ++k)
        rook_points[c * kRooks + static_cast<std::size_t>(k)] =
            rook_point(batch[c] % w, batch[c] / w, k);
    trace(rook_points, rook_hits, [&](std::size_t k) {
      const int i = batch[k / kRooks];
      return chained(i % w, i / w);
    });
    st.rays += rook_points.size();
    st.candidates += batch.size();
    // A pixel whose rooks all show its centre's surface keeps its colour (judged in
    // parallel; the growth follows in the batch's order).
    in_blocks(batch.size(), [&](std::size_t c) {
      const int x = batch[c] % w, y = batch[c] / w;
      const PrimaryHit* r = &rook_hits[c * kRooks];
      const Seen centre = seen(x, y);
      bool on_centre = true;
      for (int k = 0; k < kRooks; ++k)
        on_centre = on_centre && centre.holds(r[k], tol, 1.0f);
      if (!on_centre) state(x, y) |= kSilhouette;
    });
    if (!grow) continue;
    for (std::size_t c = 0; c < batch.size(); ++c) {
      const int x = batch[c] % w, y = batch[c] / w;
      if (!(state(x, y) & kSilhouette)) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h || (state(qx, qy) & kQueued))
            continue;
          if (eligible(qx, qy)) enqueue(qx, qy);
        }
    }
  }
  queue = {};

  const int rows = band_rows(w);
  for (int y0 = 0; y0 < h; y0 += rows) {
    const int y1 = std::min(h, y0 + rows);
    // The band's silhouettes, their rooks traced again (a few per cent of the pixels:
    // cheaper than holding every candidate's hits).
    b.silhouettes.clear();
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x)
        if (state(x, y) & kSilhouette) b.silhouettes.push_back((y - y0) * w + x);
    const std::size_t nsil = b.silhouettes.size();
    if (nsil == 0) continue;
    slopes_y0 = slopes_y1 = 0;  // none while the band's are computed
    const int sy0 = std::max(0, y0 - kLookup), sy1 = std::min(h, y1 + kLookup);
    band_slopes.resize(static_cast<std::size_t>(sy1 - sy0) * static_cast<std::size_t>(w));
    parallel_for(sy1 - sy0, threads, [&](int r) {
      for (int x = 0; x < w; ++x)
        band_slopes[static_cast<std::size_t>(r) * static_cast<std::size_t>(w) +
                    static_cast<std::size_t>(x)] = surface_slope(f, x, sy0 + r);
    });
    slopes_y0 = sy0;
    slopes_y1 = sy1;
    b.points.resize(nsil * kRooks);
    b.hits.resize(nsil * kRooks);
    for (std::size_t e = 0; e < nsil; ++e)
      for (int k = 0; k < kRooks; ++k)
        b.points[e * kRooks + static_cast<std::size_t>(k)] =
            rook_point(b.silhouettes[e] % w, y0 + b.silhouettes[e] / w, k);
    trace(b.points, b.hits, [&](std::size_t k) {
      const int i = b.silhouettes[k / kRooks];
      return chained(i % w, y0 + i / w);
    });
    st.rays += b.points.size();
    // One whose rooks agree with each other on another surface is their mean (as the
    // reference, which never sees the centre); one whose rooks disagree gets all the
    // samples.
    b.counts.resize(nsil);
    for (std::size_t e = 0; e < nsil; ++e) {
      const PrimaryHit* r = &b.hits[e * kRooks];
      const float slope = seen(b.silhouettes[e] % w, y0 + b.silhouettes[e] / w).slope;
      bool agree = true;
      for (int k = 1; k < kRooks; ++k)
        agree = agree &&
                on_surface(r[0].id, r[0].depth, slope, r[k], tol, 1.0f, r[0].bounces);
      b.counts[e] = agree ? kRooks : samples;
    }
    const std::size_t m = b.silhouettes.size();
    if (m == 0) continue;
    st.silhouette_pixels += m;
    // 2. The other samples of the pixels whose rooks disagree.
    b.first_more.assign(m, 0);
    b.more_points.clear();
    b.more_of.clear();
    for (std::size_t e = 0; e < m; ++e) {
      b.first_more[e] = b.more_points.size();
      if (b.counts[e] == kRooks) continue;
      const std::size_t i = static_cast<std::size_t>(b.silhouettes[e]);
      const int x = static_cast<int>(i % static_cast<std::size_t>(w));
      const int y = y0 + static_cast<int>(i / static_cast<std::size_t>(w));
      for (std::size_t k = 0; k < extra; ++k) {
        b.more_points.emplace_back(
            x + static_cast<double>(sampler.offsets[kRooks + k].x),
            y + static_cast<double>(sampler.offsets[kRooks + k].y));
        b.more_of.push_back(chained(x, y) ? 1 : 0);
      }
    }
    b.more_hits.resize(b.more_points.size());
    trace(b.more_points, b.more_hits, [&](std::size_t k) { return b.more_of[k] != 0; });
    st.rays += b.more_points.size();
    // 3. Each sample's colour from the pixels that show its surface.
    // Colour plane c's sample k of silhouette e at (c * m + e) * stride + k.
    const std::size_t stride = static_cast<std::size_t>(samples);
    b.colors.assign(nc * m * stride, V3f(0, 0, 0));
    b.shaded.assign(m * stride, 0);
    parallel_for(static_cast<int>(m), threads, [&](int ei) {
      const auto e = static_cast<std::size_t>(ei);
      const std::size_t i = static_cast<std::size_t>(b.silhouettes[e]);
      const int px = static_cast<int>(i % static_cast<std::size_t>(w));
      const int py = y0 + static_cast<int>(i / static_cast<std::size_t>(w));
      for (int k = 0; k < b.counts[e]; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const PrimaryHit& hit = k < kRooks ? b.hits[e * kRooks + ks]
                                           : b.more_hits[b.first_more[e] + ks - kRooks];
        const double u = px + static_cast<double>(sampler.offsets[ks].x);
        const double v = py + static_cast<double>(sampler.offsets[ks].y);
        const auto matches = [&](int qx, int qy, float reach) {
          return (hit.bounces > 0 ? seen(qx, qy) : direct(qx, qy)).holds(hit, tol, reach);
        };
        // Bilinear among the four centres around the sample that show its surface.
        int qxs[4], qys[4];
        float wts[4];
        int used = 0;
        float weight = 0;
        for_bilinear_corners(u, v, w, h, [&](int qx, int qy, float wt) {
          if (!matches(qx, qy, 1.5f)) return;
          qxs[used] = qx;
          qys[used] = qy;
          wts[used++] = wt;
          weight += wt;
        });
        auto slot = [&](std::size_t c) -> V3f& {
          return b.colors[(c * m + e) * stride + ks];
        };
        if (weight > 1e-4f) {
          for (std::size_t c = 0; c < nc; ++c) {
            V3f sum(0, 0, 0);
            for (int q = 0; q < used; ++q) sum += (*inputs[c])(qxs[q], qys[q]) * wts[q];
            slot(c) = sum * (1.0f / weight);
          }
          continue;
        }
        // Else the nearest centre of the 5 x 5 that shows it. Seen through a mirror or
        // glass, a surface's depth changes fast across the image (a grazing reflection,
        // a lens's magnification), so there the nearest centre whose chain ends on the
        // same object serves as well: shading the sample would cost its chain and its
        // shadow rays.
        double best = 1e30;
        int bx = -1, by = -1;
        const auto nearest = [&](auto&& shows) {
          for (int qy = std::max(0, py - kLookup); qy <= std::min(h - 1, py + kLookup);
               ++qy)
            for (int qx = std::max(0, px - kLookup); qx <= std::min(w - 1, px + kLookup);
                 ++qx) {
              const double dx = qx + 0.5 - u, dy = qy + 0.5 - v;
              const double d2 = dx * dx + dy * dy;
              if (d2 >= best) continue;
              if (!shows(qx, qy, static_cast<float>(std::abs(dx) + std::abs(dy))))
                continue;
              best = d2;
              bx = qx;
              by = qy;
            }
        };
        nearest(matches);
        // (A sample that still finds no centre is shaded: taking the pixel's own colour
        // there instead cost 0.07 points of the share above 1 JND against the reference,
        // 0.744 -> 0.815 %, every 10th frame of the atrium at 320x240, for 15 % of the
        // run's time at 96x72.)
        if (best >= 1e30 && hit.bounces > 0)
          nearest([&](int qx, int qy, float) {
            const Seen q = seen(qx, qy);
            return q.id == hit.id && q.bounces == hit.bounces;
          });
        if (best >= 1e30) {
          b.shaded[e * stride + ks] = 1;
          continue;
        }
        for (std::size_t c = 0; c < nc; ++c) slot(c) = (*inputs[c])(bx, by);
      }
    });
    // 4. Samples no pixel nearby shows: shaded by the tracer, in order.
    std::vector<V2d> shade_points;
    std::vector<std::size_t> shade_slots;
    for (std::size_t e = 0; e < m; ++e)
      for (int k = 0; k < b.counts[e]; ++k) {
        const std::size_t slot = e * stride + static_cast<std::size_t>(k);
        if (!b.shaded[slot]) continue;
        const std::size_t i = static_cast<std::size_t>(b.silhouettes[e]);
        const int px = static_cast<int>(i % static_cast<std::size_t>(w));
        const int py = y0 + static_cast<int>(i / static_cast<std::size_t>(w));
        shade_points.emplace_back(
            px + static_cast<double>(sampler.offsets[static_cast<std::size_t>(k)].x),
            py + static_cast<double>(sampler.offsets[static_cast<std::size_t>(k)].y));
        shade_slots.push_back(slot);
      }
    if (!shade_points.empty()) {
      std::vector<V3f> shaded(shade_points.size());
      sampler.shade(f.camera, shade_points, 1.0f / std::sqrt(static_cast<float>(samples)),
                    shaded);
      for (std::size_t k = 0; k < shaded.size(); ++k)
        for (std::size_t c = 0; c < nc; ++c)
          b.colors[c * m * stride + shade_slots[k]] = shaded[k];
      st.shaded_samples += shaded.size();
    }
    // 5. The box filter over the pixel: the mean of its samples.
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t e = 0; e < m; ++e) {
        const std::size_t i = static_cast<std::size_t>(b.silhouettes[e]);
        V3f sum(0, 0, 0);
        for (int k = 0; k < b.counts[e]; ++k)
          sum += b.colors[(c * m + e) * stride + static_cast<std::size_t>(k)];
        (*outputs[c])[static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) + i] =
            sum * (1.0f / static_cast<float>(b.counts[e]));
      }
  }
}

}  // namespace wt
