#include "engine/filter/motion_compensated_filter.hpp"

#include "engine/scene/scene.hpp"
#include "engine/util/error.hpp"
#include "engine/util/parallel.hpp"
#include "engine/warp/warp_equation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace wt {

namespace {

static_assert(sizeof(V3f) == 3 * sizeof(float),
              "the spatial pass reads colour planes as floats");

constexpr int kMaxRadius = 4;  // 9 taps
constexpr float kInf = std::numeric_limits<float>::infinity();

bool is_background(float depth) { return !(depth < kInf); }  // +inf (and NaN) depth

// Gaussian weights w[k] = exp(-k^2 / (2 sigma^2)) for k = 0..radius (not normalised:
// every use renormalises over the taps that exist).
std::array<float, kMaxRadius + 1> gaussian(int radius, float sigma) {
  std::array<float, kMaxRadius + 1> w{};
  for (int k = 0; k <= radius; ++k) {
    const double x = static_cast<double>(k) / static_cast<double>(sigma);
    w[static_cast<std::size_t>(k)] = static_cast<float>(std::exp(-0.5 * x * x));
  }
  return w;
}

struct Surface {
  bool background;
  std::uint32_t id;
  float depth;      // predicted depth in the frame the tap reads
  float tolerance;  // accepted depth difference there
};

// A neighbouring frame as the temporal pass reads it (raw pointers: the loop writes
// floats, which would otherwise make the compiler reload every plane's data pointer).
struct Neighbour {
  const V3f* color = nullptr;
  const float* depth = nullptr;
  const std::uint32_t* id = nullptr;
  int width = 0, height = 0;
  WarpEquation eq;
};

Neighbour neighbour(const Frame* f, const Camera& from) {
  Neighbour n;
  if (!f) return n;
  n.color = f->color.data();
  n.depth = f->depth.data();
  n.id = f->id.data();
  n.width = f->width();
  n.height = f->height();
  n.eq = warp_equation(from, f->camera);
  return n;
}

bool same_surface(const Surface& s, const Neighbour& f, std::size_t i) {
  const float d = f.depth[i];
  if (s.background || is_background(d)) return s.background && is_background(d);
  return f.id[i] == s.id && std::abs(d - s.depth) <= s.tolerance;
}

void check_frame(const Frame& f, bool centre) {
  const int w = f.camera.width, h = f.camera.height;
  auto fits = [&](const auto& p) { return p.width() == w && p.height() == h; };
  if (w < 1 || h < 1)
    throw Error("filter_frame: frame " + std::to_string(f.index) +
                " has an empty camera");
  if (!fits(f.color) || !fits(f.depth) || !fits(f.id) || (centre && !fits(f.material)))
    throw Error("filter_frame: frame " + std::to_string(f.index) +
                " has planes of another size than its camera");
}

int temporal_radius(const FilterOptions& o, std::uint8_t material) {
  int taps = o.temporal_taps;
  const auto m = static_cast<MaterialClass>(material);
  if (m == MaterialClass::Mirror || m == MaterialClass::Glass)
    taps = std::min(taps, o.specular_temporal_taps);
  if (m == MaterialClass::Glossy) taps = std::min(taps, o.glossy_temporal_taps);
  return taps / 2;
}

// The centre frame's planes as the temporal pass reads them.
struct CentreView {
  const V3f* color;
  const float* depth;
  const std::uint32_t* id;
  const std::uint8_t* material;
  int width, height;
};

using Sides =
    std::array<std::array<Neighbour, kMaxRadius>, 2>;  // [0]: before, [1]: after
using Weights = std::array<float, kMaxRadius + 1>;

// The smaller in magnitude of the two one-sided depth differences at a pixel along one
// axis, among neighbours that are not background: the surface's own slope, not the jump
// at a silhouette next door. Along x on the centre's depth row; along y from the rows
// above and below (null outside the image).
inline float slope_x(const float* row, int x, int w) {
  const float own = row[x];
  float best = kInf;
  if (x - 1 >= 0) {
    const float d = row[x - 1];
    if (!is_background(d)) best = std::min(best, std::abs(d - own));
  }
  if (x + 1 < w) {
    const float d = row[x + 1];
    if (!is_background(d)) best = std::min(best, std::abs(d - own));
  }
  return best < kInf ? best : 0.0f;
}

inline float slope_y(const float* up, const float* row, const float* down, int x) {
  const float own = row[x];
  float best = kInf;
  if (up) {
    const float d = up[x];
    if (!is_background(d)) best = std::min(best, std::abs(d - own));
  }
  if (down) {
    const float d = down[x];
    if (!is_background(d)) best = std::min(best, std::abs(d - own));
  }
  return best < kInf ? best : 0.0f;
}

constexpr std::size_t kPrefetchAhead = 16;  // texels (8 to 64 measure the same)

// One neighbour frame for one row of the centre frame: H's first and last columns, its
// second column times the row's v (the sum keeps the warp equation's order of operations,
// so the projection is bit for bit `WarpEquation::apply`).
struct RowWarp {
  const V3f* color;
  const float* depth;
  const std::uint32_t* id;
  int width, height;
  std::size_t size;  // width * height
  double h0[3], hv[3], h2[3], e[3];
};

// The projections of a run of pixels of one row into one neighbour, computed ahead of the
// taps (a loop the compiler vectorises): the warp equation in double as
// `WarpEquation::apply`, whether the point lands in front of the camera and inside the
// image, and the bilinear footprint there.
constexpr int kChunk = 64;
struct Projection {
  alignas(16) int x0[kChunk];
  alignas(16) int y0[kChunk];
  alignas(16) float fx[kChunk];
  alignas(16) float fy[kChunk];
  alignas(16) float ratio[kChunk];  // q.z = z2 / z1
  alignas(16) int ok[kChunk];  // nonzero: in front of the camera and inside the image
};

// u1 and delta hold an even count of entries >= n (the SSE2 version does two at a time).
void project(const RowWarp& f, const double* u1, const double* delta, int n,
             Projection& p) {
  const double fw = f.width, fh = f.height;
  for (int i = 0; i < n; ++i) {
    const double q0 = f.h0[0] * u1[i] + f.hv[0] + f.h2[0] + delta[i] * f.e[0];
    const double q1 = f.h0[1] * u1[i] + f.hv[1] + f.h2[1] + delta[i] * f.e[1];
    const double q2 = f.h0[2] * u1[i] + f.hv[2] + f.h2[2] + delta[i] * f.e[2];
    const double iz = 1.0 / q2;
    const double u2 = q0 * iz, v2 = q1 * iz;
    const bool ok = (q2 > kMinQz) & (u2 >= 0) & (u2 < fw) & (v2 >= 0) & (v2 < fh);
    // Clamped so that the conversions below stay defined where !ok (NaN goes to -0.5); a
    // point that is ok lies in [-0.5, size - 0.5) and keeps its value.
    const double sx = std::min(1.0e9, std::max(-0.5, u2 - 0.5)),
                 sy = std::min(1.0e9, std::max(-0.5, v2 - 0.5));
    const int x0 = static_cast<int>(sx + 1.0) - 1,
              y0 = static_cast<int>(sy + 1.0) - 1;  // floor: sx, sy >= -0.5
    p.x0[i] = x0;
    p.y0[i] = y0;
    p.fx[i] = static_cast<float>(sx - x0);
    p.fy[i] = static_cast<float>(sy - y0);
    p.ratio[i] = static_cast<float>(q2);
    p.ok[i] = ok ? 1 : 0;
  }
}

// The temporal taps of row y of the motion-compensated variant.
void temporal_row_compensated(const CentreView& c, int y, const Sides& sides,
                              const std::array<int, 256>& radius_of,
                              const Weights& time_w, float tolerance, V3f* out) {
  const int w = c.width, h = c.height;
  const std::size_t stride = static_cast<std::size_t>(w);
  const std::size_t row0 = static_cast<std::size_t>(y) * stride;
  const V3f* const ccol = c.color + row0;
  const float* const cdep = c.depth + row0;
  const std::uint32_t* const cid = c.id + row0;
  const std::uint8_t* const cmat = c.material + row0;
  const float* const dup = y > 0 ? cdep - stride : nullptr;
  const float* const ddown = y + 1 < h ? cdep + stride : nullptr;
  const double v1 = y + 0.5;

  // Per side the neighbours that exist, nearest first, up to the first missing one.
  std::array<std::array<RowWarp, kMaxRadius>, 2> rw{};
  std::array<int, 2> present{};
  for (int side = 0; side < 2; ++side) {
    int n = 0;
    for (int k = 0; k < kMaxRadius; ++k) {
      const Neighbour& f =
          sides[static_cast<std::size_t>(side)][static_cast<std::size_t>(k)];
      if (!f.color) break;
      RowWarp& r = rw[static_cast<std::size_t>(side)][static_cast<std::size_t>(k)];
      r.color = f.color;
      r.depth = f.depth;
      r.id = f.id;
      r.width = f.width;
      r.height = f.height;
      r.size = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
      for (int i = 0; i < 3; ++i) {
        r.h0[i] = f.eq.h[i][0];
        r.hv[i] = f.eq.h[i][1] * v1;
        r.h2[i] = f.eq.h[i][2];
        r.e[i] = f.eq.e[i];
      }
      ++n;
    }
    present[static_cast<std::size_t>(side)] = n;
  }

  std::array<std::array<Projection, kMaxRadius>, 2> proj;
  for (int x_begin = 0; x_begin < w; x_begin += kChunk) {
    const int n = std::min(kChunk, w - x_begin);
    int chunk_r = 0;
    alignas(16) double u1s[kChunk], deltas[kChunk];
    for (int i = 0; i < n; ++i) {
      const int x = x_begin + i;
      chunk_r = std::max(chunk_r, radius_of[cmat[x]]);
      u1s[i] = x + 0.5;
      deltas[i] = disparity(cdep[x]);
    }
    if (n % 2) {  // the projection's padding (never read)
      u1s[n] = x_begin + n + 0.5;
      deltas[n] = 0.0;
    }
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < std::min(chunk_r, present[static_cast<std::size_t>(side)]); ++k)
        project(rw[static_cast<std::size_t>(side)][static_cast<std::size_t>(k)], u1s,
                deltas, n,
                proj[static_cast<std::size_t>(side)][static_cast<std::size_t>(k)]);
    for (int i = 0; i < n; ++i) {
      const int x = x_begin + i;
      const V3f own = ccol[x];
      const int r = radius_of[cmat[x]];
      if (r == 0) {
        out[x] = own;
        continue;
      }
      const float z1 = cdep[x];
      const bool background = is_background(z1);
      const float slack =
          background ? 0.0f : slope_x(cdep, x, w) + slope_y(dup, cdep, ddown, x);
      const std::uint32_t id = cid[x];
      float wsum = time_w[0];
      V3f acc = own * time_w[0];
      for (int side = 0; side < 2; ++side) {
        const int kmax = std::min(r, present[static_cast<std::size_t>(side)]);
        const RowWarp* const frames = rw[static_cast<std::size_t>(side)].data();
        for (int k = 1; k <= kmax; ++k) {
          const RowWarp& f = frames[k - 1];
          const Projection& p =
              proj[static_cast<std::size_t>(side)][static_cast<std::size_t>(k - 1)];
          if (!p.ok[i]) break;  // behind the camera or outside the image
          const int fw = f.width, fh = f.height;
          // The point's depth there is q.z z1; the texels sit up to a pixel away from it,
          // so the surface's slope widens the test (scaled like the depth).
          const float ratio = p.ratio[i];
          const float z2 = background ? kInf : ratio * z1;
          const float tol = tolerance * z2 + slack * ratio;
          const int x0 = p.x0[i], y0 = p.y0[i];
          const float fx = p.fx[i], fy = p.fy[i];
          const float bw[4] = {(1.0f - fx) * (1.0f - fy), fx * (1.0f - fy),
                               (1.0f - fx) * fy, fx * fy};
          // The four texels without branches on their outcome (they mispredict at edges):
          // a texel outside the image is read clamped and weighted 0.
          std::size_t j[4];
          float wk[4];
          if (x0 >= 0 && y0 >= 0 && x0 + 1 < fw && y0 + 1 < fh) {
            j[0] = static_cast<std::size_t>(y0) * static_cast<std::size_t>(fw) +
                   static_cast<std::size_t>(x0);
            j[1] = j[0] + 1;
            j[2] = j[0] + static_cast<std::size_t>(fw);
            j[3] = j[2] + 1;
            // The row below is the one this row of the centre frame reads first: fetch it
            // ahead of the trajectory (the hardware prefetcher loses track of 24
            // streams).
            const std::size_t ahead = std::min(j[2] + kPrefetchAhead, f.size - 1);
            __builtin_prefetch(f.depth + ahead);
            __builtin_prefetch(f.id + ahead);
            __builtin_prefetch(f.color + ahead);
            for (int t = 0; t < 4; ++t) {
              const float d = f.depth[j[t]];
              const bool bg = is_background(d);
              const bool same =
                  background ? bg
                             : (!bg & (f.id[j[t]] == id) & (std::abs(d - z2) <= tol));
              wk[t] = same ? bw[t] : 0.0f;
            }
          } else {
            for (int t = 0; t < 4; ++t) {
              const int tx = x0 + (t & 1), ty = y0 + (t >> 1);
              const bool inside = tx >= 0 && ty >= 0 && tx < fw && ty < fh;
              const int cx = std::clamp(tx, 0, fw - 1), cy = std::clamp(ty, 0, fh - 1);
              j[t] = static_cast<std::size_t>(cy) * static_cast<std::size_t>(fw) +
                     static_cast<std::size_t>(cx);
              const float d = f.depth[j[t]];
              const bool bg = is_background(d);
              const bool same =
                  background ? bg
                             : (!bg & (f.id[j[t]] == id) & (std::abs(d - z2) <= tol));
              wk[t] = inside && same ? bw[t] : 0.0f;
            }
          }
          float tap_w = 0.0f;
          V3f tap(0.0f, 0.0f, 0.0f);
          for (int t = 0; t < 4; ++t) {
            tap += f.color[j[t]] * wk[t];
            tap_w += wk[t];
          }
          if (tap_w <= 0.0f) break;  // the trajectory is broken: another surface
          const float tw = time_w[static_cast<std::size_t>(k)];
          acc += tap * tw;
          wsum += tap_w * tw;
        }
      }
      out[x] = acc / wsum;
    }
  }
}

// The temporal taps of row y of the time-axis variant: the same pixel of each frame, the
// same surface test.
void temporal_row_time_axis(const CentreView& c, int y, const Sides& sides,
                            const std::array<int, 256>& radius_of, const Weights& time_w,
                            float tolerance, V3f* out) {
  const int w = c.width, h = c.height;
  const std::size_t stride = static_cast<std::size_t>(w);
  const std::size_t row0 = static_cast<std::size_t>(y) * stride;
  const float* const cdep = c.depth + row0;
  const float* const dup = y > 0 ? cdep - stride : nullptr;
  const float* const ddown = y + 1 < h ? cdep + stride : nullptr;
  for (int x = 0; x < w; ++x) {
    const V3f own = c.color[row0 + static_cast<std::size_t>(x)];
    const int r = radius_of[c.material[row0 + static_cast<std::size_t>(x)]];
    if (r == 0) {
      out[x] = own;
      continue;
    }
    const float z1 = cdep[x];
    const bool background = is_background(z1);
    const float slack =
        background ? 0.0f : slope_x(cdep, x, w) + slope_y(dup, cdep, ddown, x);
    const Surface s{background, c.id[row0 + static_cast<std::size_t>(x)], z1,
                    tolerance * z1 + slack};
    float wsum = time_w[0];
    V3f acc = own * time_w[0];
    for (int side = 0; side < 2; ++side) {
      for (int k = 1; k <= r; ++k) {
        const Neighbour& f =
            sides[static_cast<std::size_t>(side)][static_cast<std::size_t>(k - 1)];
        if (!f.color) break;
        if (x >= f.width || y >= f.height) break;
        const std::size_t j =
            static_cast<std::size_t>(y) * static_cast<std::size_t>(f.width) +
            static_cast<std::size_t>(x);
        if (!same_surface(s, f, j)) break;
        const float tw = time_w[static_cast<std::size_t>(k)];
        acc += f.color[j] * tw;
        wsum += tw;
      }
    }
    out[x] = acc / wsum;
  }
}

}  // namespace

void validate(const FilterOptions& o) {
  auto odd = [](int taps, const char* name) {
    if (taps < 1 || taps > 2 * kMaxRadius + 1 || taps % 2 == 0)
      throw Error(std::string("filter: ") + name + " must be odd, 1 to 9 (got " +
                  std::to_string(taps) + ")");
  };
  odd(o.spatial_taps, "spatial_taps");
  odd(o.temporal_taps, "temporal_taps");
  odd(o.specular_temporal_taps, "specular_temporal_taps");
  odd(o.glossy_temporal_taps, "glossy_temporal_taps");
  if (!(o.sigma_space > 0.0f) || !std::isfinite(o.sigma_space))
    throw Error("filter: sigma_space must be finite and > 0");
  if (!(o.sigma_time > 0.0f) || !std::isfinite(o.sigma_time))
    throw Error("filter: sigma_time must be finite and > 0");
  if (!(o.depth_tolerance >= 0.0f) || !std::isfinite(o.depth_tolerance))
    throw Error("filter: depth_tolerance must be finite and >= 0");
  if (o.threads < 1) throw Error("filter: threads must be >= 1");
}

std::size_t filter_working_set_bytes(int width, int height) {
  const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) *
                        static_cast<std::size_t>(std::max(height, 0));
  return 3 * n * sizeof(V3f);  // temporal, horizontal and the output
}

namespace {
// Pixels of an antialiased object whose 3x3 neighbourhood is that object keep the centre
// frame's colour.
void pass_antialiased_through(const Frame& c, const std::vector<std::uint8_t>& objects,
                              int threads, Plane<V3f>& out) {
  const int w = c.width(), h = c.height();
  parallel_for(h, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t id = c.id(x, y);
      if (id >= objects.size() || !objects[id]) continue;
      bool interior = true;
      for (int dy = -1; dy <= 1 && interior; ++dy)
        for (int dx = -1; dx <= 1 && interior; ++dx)
          interior =
              c.id(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1)) == id;
      if (interior) out(x, y) = c.color(x, y);
    }
  });
}
}  // namespace

Plane<V3f> filter_frame(std::span<const Frame* const> window, int centre,
                        const FilterOptions& options) {
  Plane<V3f> out;
  filter_frame(window, centre, options, out, nullptr);
  return out;
}

void filter_frame(std::span<const Frame* const> window, int centre,
                  const FilterOptions& options, Plane<V3f>& out,
                  FilterWorkspace* workspace) {
  validate(options);
  if (centre < 0 || static_cast<std::size_t>(centre) >= window.size() ||
      !window[static_cast<std::size_t>(centre)])
    throw Error("filter_frame: the centre frame is missing from the window");
  const Frame& c = *window[static_cast<std::size_t>(centre)];
  check_frame(c, true);
  const int w = c.width(), h = c.height();
  using Variant = FilterOptions::Variant;
  const int radius =
      options.variant == Variant::SpatialOnly ? 0 : options.temporal_taps / 2;

  // The neighbours, index k - 1 for offset -k (before) and +k (after); null where
  // missing.
  std::array<Neighbour, kMaxRadius> before{}, after{};
  for (int k = 1; k <= radius; ++k) {
    const auto slot = static_cast<std::size_t>(k - 1);
    const long lo = static_cast<long>(centre) - k, hi = static_cast<long>(centre) + k;
    const Frame* b = lo >= 0 ? window[static_cast<std::size_t>(lo)] : nullptr;
    const Frame* a = hi < static_cast<long>(window.size())
                         ? window[static_cast<std::size_t>(hi)]
                         : nullptr;
    for (const Frame* f : {b, a})
      if (f) check_frame(*f, false);
    before[slot] = neighbour(b, c.camera);
    after[slot] = neighbour(a, c.camera);
  }
  const auto time_w = gaussian(kMaxRadius, options.sigma_time);
  const int sr = options.spatial_taps / 2;
  const auto space_w = gaussian(sr, options.sigma_space);
  const bool compensate = options.variant == Variant::MotionCompensated;

  FilterWorkspace local;
  FilterWorkspace& ws = workspace ? *workspace : local;
  if (ws.temporal.width() != w || ws.temporal.height() != h)
    ws.temporal = Plane<V3f>(w, h);
  if (ws.horizontal.width() != w || ws.horizontal.height() != h)
    ws.horizontal = Plane<V3f>(w, h);
  if (out.width() != w || out.height() != h) out = Plane<V3f>(w, h);
  Plane<V3f>& temporal = ws.temporal;
  Plane<V3f>& horizontal = ws.horizontal;

  // Temporal pass, along each pixel's trajectory. The arithmetic of every tap
  // (projection, tests, weights, the order of the sums) is the straightforward one,
  // written on raw row pointers with the per-row and per-frame invariants hoisted.
  std::array<int, 256> radius_of{};
  for (int m = 0; m < 256; ++m)
    radius_of[static_cast<std::size_t>(m)] =
        std::min(radius, temporal_radius(options, static_cast<std::uint8_t>(m)));
  std::array<std::array<Neighbour, kMaxRadius>, 2> sides{before, after};
  const CentreView cv{
      c.color.data(), c.depth.data(), c.id.data(), c.material.data(), w, h};
  V3f* const temporal_data = temporal.data();
  const float tolerance = options.depth_tolerance;
  parallel_for(h, options.threads, [&](int y) {
    V3f* const row_out =
        temporal_data + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    if (compensate)
      temporal_row_compensated(cv, y, sides, radius_of, time_w, tolerance, row_out);
    else
      temporal_row_time_axis(cv, y, sides, radius_of, time_w, tolerance, row_out);
  });

  // Spatial pass: rows, then columns, renormalised where the support leaves the image.
  // Each channel's sum runs in the order of the taps (centre, then -1, +1, -2, +2, ...);
  // the loops run over the planes' floats (3 a pixel) so that they vectorise.
  const float* const tsrc = reinterpret_cast<const float*>(temporal.data());
  float* const hdst = reinterpret_cast<float*>(horizontal.data());
  const std::size_t row_floats = 3 * static_cast<std::size_t>(w);
  parallel_for(h, options.threads, [&](int y) {
    const float* row = tsrc + static_cast<std::size_t>(y) * row_floats;
    float* dst = hdst + static_cast<std::size_t>(y) * row_floats;
    const auto border = [&](int x) {
      const std::size_t i = 3 * static_cast<std::size_t>(x);
      float acc[3] = {row[i] * space_w[0], row[i + 1] * space_w[0],
                      row[i + 2] * space_w[0]};
      float wsum = space_w[0];
      for (int k = 1; k <= sr; ++k) {
        const float sw = space_w[static_cast<std::size_t>(k)];
        const std::size_t o = 3 * static_cast<std::size_t>(k);
        if (x - k >= 0) {
          for (std::size_t ch = 0; ch < 3; ++ch) acc[ch] += row[i - o + ch] * sw;
          wsum += sw;
        }
        if (x + k < w) {
          for (std::size_t ch = 0; ch < 3; ++ch) acc[ch] += row[i + o + ch] * sw;
          wsum += sw;
        }
      }
      for (std::size_t ch = 0; ch < 3; ++ch) dst[i + ch] = acc[ch] / wsum;
    };
    if (w <= 2 * sr) {
      for (int x = 0; x < w; ++x) border(x);
      return;
    }
    for (int x = 0; x < sr; ++x) border(x);
    for (int x = w - sr; x < w; ++x) border(x);
    // The interior: the whole support inside, the same sum of weights everywhere.
    float interior_sum = space_w[0];
    for (int k = 1; k <= sr; ++k) {
      interior_sum += space_w[static_cast<std::size_t>(k)];
      interior_sum += space_w[static_cast<std::size_t>(k)];
    }
    const std::size_t lo = 3 * static_cast<std::size_t>(sr),
                      hi = 3 * static_cast<std::size_t>(w - sr);
    for (std::size_t i = lo; i < hi; ++i) dst[i] = row[i] * space_w[0];
    for (int k = 1; k <= sr; ++k) {
      const float sw = space_w[static_cast<std::size_t>(k)];
      const std::size_t o = 3 * static_cast<std::size_t>(k);
      for (std::size_t i = lo; i < hi; ++i) dst[i] += row[i - o] * sw;
      for (std::size_t i = lo; i < hi; ++i) dst[i] += row[i + o] * sw;
    }
    for (std::size_t i = lo; i < hi; ++i) dst[i] /= interior_sum;
  });
  const float* const hsrc = reinterpret_cast<const float*>(horizontal.data());
  float* const odst = reinterpret_cast<float*>(out.data());
  parallel_for(h, options.threads, [&](int y) {
    const float* row = hsrc + static_cast<std::size_t>(y) * row_floats;
    float* dst = odst + static_cast<std::size_t>(y) * row_floats;
    for (std::size_t i = 0; i < row_floats; ++i) dst[i] = row[i] * space_w[0];
    float wsum = space_w[0];
    for (int k = 1; k <= sr; ++k) {
      const float sw = space_w[static_cast<std::size_t>(k)];
      if (y - k >= 0) {
        const float* up = hsrc + static_cast<std::size_t>(y - k) * row_floats;
        for (std::size_t i = 0; i < row_floats; ++i) dst[i] += up[i] * sw;
        wsum += sw;
      }
      if (y + k < h) {
        const float* down = hsrc + static_cast<std::size_t>(y + k) * row_floats;
        for (std::size_t i = 0; i < row_floats; ++i) dst[i] += down[i] * sw;
        wsum += sw;
      }
    }
    for (std::size_t i = 0; i < row_floats; ++i) dst[i] /= wsum;
  });
  if (!options.antialiased_objects.empty())
    pass_antialiased_through(c, options.antialiased_objects, options.threads, out);
}

}  // namespace wt
