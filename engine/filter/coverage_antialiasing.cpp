#include "engine/filter/coverage_antialiasing.hpp"

#include "engine/frame/bilinear_corners.hpp"
#include "engine/frame/surface_match.hpp"
#include "engine/util/error.hpp"
#include "engine/util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace wt {

namespace {

constexpr int kRooks = 4;
constexpr int kBandRows = 32;  // rows resolved at a time: bounds the buffers
constexpr int kLookup = 2;     // the nearest same-surface pixel within a 5 x 5
struct Band {
  std::vector<V2d> points;
  std::vector<PrimaryHit> hits;       // kRooks per pixel of the band
  std::vector<float> slope;           // per pixel of the band
  std::vector<int> silhouettes;       // pixels of the band (index in the band)
  std::vector<int> counts;            // samples of each: the rooks, or all
  std::vector<int> candidates;        // pixels whose rooks are traced (index in the band)
  std::vector<std::size_t> rooks_of;  // each silhouette's candidate (its rooks' hits)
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
  const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) * kBandRows;
  constexpr std::size_t kMax = 16;
  // Rook points and hits and a slope per pixel; for every pixel of a band at most: the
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
  return chains + n * (kRooks * (sizeof(V2d) + sizeof(PrimaryHit)) + sizeof(float)) +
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
  const std::size_t extra = static_cast<std::size_t>(samples - kRooks);
  Band b;
  const ChainEnds ends = chains ? chain_ends(f, sampler, skip, st.rays) : ChainEnds{};
  auto chained = [&](int x, int y) {
    return !ends.empty() && ends.end(x, y).bounces > 0;
  };
  // What the centre of (x, y) shows directly, and what it shows at the end of its chain
  // where it is a mirror or glass (else the same).
  auto direct = [&](int x, int y) {
    return Seen{f.id(x, y), f.depth(x, y), surface_slope(f, x, y), 0};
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
  auto chain_edge = [&](int x, int y) {
    const Seen c = seen(x, y);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
        if (!chained(qx, qy) || !c.holds(ends.end(qx, qy), tol, 1.5f)) return true;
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

  for (int y0 = 0; y0 < h; y0 += kBandRows) {
    const int y1 = std::min(h, y0 + kBandRows);
    const std::size_t n = static_cast<std::size_t>(y1 - y0) * static_cast<std::size_t>(w);
    // 1. Detection: the rooks of every pixel of the band (tracing them only next to
    // another surface's pixel centre measured no faster on the conference room and
    // missed thin features: 3.89 % above 1 JND against 3.79 %).
    b.slope.resize(n);
    b.candidates.clear();
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i =
            static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(w) +
            static_cast<std::size_t>(x);
        b.slope[i] = seen(x, y).slope;
        if (skip && (*skip)(x, y)) continue;
        if (chained(x, y) && !chain_edge(x, y)) continue;
        b.candidates.push_back(static_cast<int>(i));
      }
    const std::size_t ncand = b.candidates.size();
    b.points.resize(ncand * kRooks);
    b.hits.resize(ncand * kRooks);
    for (std::size_t c = 0; c < ncand; ++c) {
      const std::size_t i = static_cast<std::size_t>(b.candidates[c]);
      const int x = static_cast<int>(i % static_cast<std::size_t>(w));
      const int y = y0 + static_cast<int>(i / static_cast<std::size_t>(w));
      for (int k = 0; k < kRooks; ++k)
        b.points[c * kRooks + static_cast<std::size_t>(k)] =
            V2d(x + static_cast<double>(sampler.offsets[static_cast<std::size_t>(k)].x),
                y + static_cast<double>(sampler.offsets[static_cast<std::size_t>(k)].y));
    }
    trace(b.points, b.hits, [&](std::size_t k) {
      const std::size_t i = static_cast<std::size_t>(b.candidates[k / kRooks]);
      return chained(static_cast<int>(i % static_cast<std::size_t>(w)),
                     y0 + static_cast<int>(i / static_cast<std::size_t>(w)));
    });
    st.rays += ncand * kRooks;
    // A pixel whose rooks all show its centre's surface keeps its colour. One whose
    // rooks agree with each other on another surface is their mean (as the reference,
    // which never sees the centre); one whose rooks disagree gets all the samples.
    b.silhouettes.clear();
    b.counts.clear();
    b.rooks_of.clear();
    for (std::size_t c = 0; c < ncand; ++c) {
      const std::size_t i = static_cast<std::size_t>(b.candidates[c]);
      const int x = static_cast<int>(i % static_cast<std::size_t>(w));
      const int y = y0 + static_cast<int>(i / static_cast<std::size_t>(w));
      const PrimaryHit* r = &b.hits[c * kRooks];
      const Seen centre = seen(x, y);
      bool on_centre = true, agree = true;
      for (int k = 0; k < kRooks; ++k) {
        on_centre = on_centre && centre.holds(r[k], tol, 1.0f);
        agree = agree && on_surface(r[0].id, r[0].depth, b.slope[i], r[k], tol, 1.0f,
                                    r[0].bounces);
      }
      if (on_centre) continue;
      b.silhouettes.push_back(static_cast<int>(i));
      b.rooks_of.push_back(c);
      b.counts.push_back(agree ? kRooks : samples);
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
    parallel_for(static_cast<int>(m), 2, [&](int ei) {
      const auto e = static_cast<std::size_t>(ei);
      const std::size_t i = static_cast<std::size_t>(b.silhouettes[e]);
      const int px = static_cast<int>(i % static_cast<std::size_t>(w));
      const int py = y0 + static_cast<int>(i / static_cast<std::size_t>(w));
      for (int k = 0; k < b.counts[e]; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const PrimaryHit& hit = k < kRooks ? b.hits[b.rooks_of[e] * kRooks + ks]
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
