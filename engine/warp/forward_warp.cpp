#include "engine/warp/forward_warp.hpp"

#include "engine/texture/retexture.hpp"
#include "engine/util/parallel.hpp"
#include "engine/warp/warp_equation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace wt {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Neighbours of the same object whose inverse depths differ by more than this share are
// taken to lie on different surfaces (an occlusion edge): the stretch and the colour
// interpolation never reach across.
constexpr float kContinuity = 0.05f;
// Half-width added to a footprint: neighbouring footprints meet only to first order (the
// Jacobian varies across the image), and a pixel centre on the seam must not fall
// between them.
constexpr double kFootprintSlack = 0.05;
// A surface stretched beyond the splat's clamp leaves gaps between its splats, through
// which farther surfaces would show. The rest of its footprint, up to this side, is
// splatted as depth without colour: a farther sample loses there and the pixel stays a
// hole for the tracer, and the blend keeps the other warp's farther samples out of it
// too. 16 pixels: a wall 9 cm ahead warped from a keyframe 80 cm from it (8x) is closed
// (tests/stream/visibility_test); the cost is the footprint's area, about the target's.
constexpr int kMaxFootprint = 16;

// What the scatter needs of a source sample.
struct ScatterSample {
  float u, v;    // destination position
  float delta;   // destination inverse depth there (0: background)
  float gu, gv;  // its gradient per destination pixel (the surface's inverse-depth plane)
  std::int16_t x0, y0;  // first pixel of the splat
  std::int16_t fx0,
      fy0;              // first pixel of the footprint (the splat, or more when clamped)
  std::uint8_t mx, my;  // splat size; mx == 0: not splatted
  std::uint8_t fx, fy;  // footprint size (>= the splat's)
};

// What the resolve needs of the winning sample.
// (Its confidence, 1 / max(1, footprint area), is min(1, det J^-1).)
struct ResolveSample {
  float ji[4];  // inverse Jacobian: source pixels per destination pixel
  float depth;  // destination z at (u, v)
};

// The winner so far at a destination pixel.
struct Candidate {
  float delta, slope;   // inverse depth at the pixel centre, |gradient|
  float dx, dy;         // pixel centre minus the sample's position
  std::int16_t sx, sy;  // the source pixel; sx < 0: none; sy < 0: a footprint, -1 - y
};

// Continuity flags of a source pixel: with its right neighbour, with the one below, and
// the whole 2x2 cell it starts.
constexpr std::uint8_t kRight = 1, kDown = 2, kCell = 4;

bool continuous(float a, float b, std::uint32_t ida, std::uint32_t idb) {
  return ida == idb && std::abs(a - b) <= kContinuity * std::max(a, b);
}

// floor and ceil for image coordinates (> -kOffset, checked by the caller): truncation
// of a positive value, without the compare and branch of the general case (the baseline
// ISA has no rounding instruction).
constexpr double kOffset = 1 << 16;
inline int floor_int(double x) { return static_cast<int>(x + kOffset) - (1 << 16); }
inline int ceil_int(double x) { return (1 << 16) - static_cast<int>(kOffset - x); }

}  // namespace

struct WarpWorkspace::Buffers {
  std::vector<ScatterSample> scatter;
  std::vector<ResolveSample> resolve;
  std::vector<float> delta;         // source inverse depth
  std::vector<std::uint8_t> flags;  // kRight, kDown, kCell
  std::vector<std::int32_t> row_lo,
      row_hi;  // destination rows a source row's footprints reach
  std::vector<Candidate> best;
  std::vector<V3f> shading;  // source colour / albedo on re-textured surfaces
};

WarpWorkspace::WarpWorkspace() : buffers(std::make_unique<Buffers>()) {}

std::size_t WarpWorkspace::bytes_for(int width, int height, bool keyframe_shading) {
  const std::size_t n =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return n * (sizeof(ScatterSample) + sizeof(ResolveSample) + sizeof(float) +
              sizeof(std::uint8_t) + sizeof(Candidate) +
              (keyframe_shading ? 0 : sizeof(V3f))) +
         2 * static_cast<std::size_t>(height) * sizeof(std::int32_t);
}

std::size_t warped_image_bytes(int width, int height) {
  const std::size_t n =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return n * (sizeof(V3f) + 3 * sizeof(float) + sizeof(std::uint32_t) +
              sizeof(std::uint8_t) + sizeof(V3f) + sizeof(std::uint8_t));
}
WarpWorkspace::~WarpWorkspace() = default;

void WarpWorkspace::release() { buffers = std::make_unique<Buffers>(); }

std::size_t WarpWorkspace::allocated_bytes() const {
  const Buffers& b = *buffers;
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(b.scatter) + bytes(b.resolve) + bytes(b.delta) + bytes(b.flags) +
         bytes(b.row_lo) + bytes(b.row_hi) + bytes(b.best) + bytes(b.shading);
}

namespace {

template <class T>
void ensure(Plane<T>& p, int w, int h) {
  if (p.width() != w || p.height() != h) p = Plane<T>(w, h);
}

// The source's inverse depth for a row, and which neighbours of each of its pixels lie
// on its surface (the row below's inverse depth is computed here too, so that rows need
// not wait for one another).
void continuity_row(const Frame& key, int y, WarpWorkspace::Buffers& b) {
  const int w = key.width(), h = key.height();
  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
  const float* depth = key.depth.data();
  float* const delta = b.delta.data() + row;
  thread_local std::vector<float> below_buffer;
  below_buffer.resize(static_cast<std::size_t>(w));
  float* const below = below_buffer.data();
  for (int x = 0; x < w; ++x)
    delta[x] = static_cast<float>(disparity(depth[row + static_cast<std::size_t>(x)]));
  if (y + 1 < h)
    for (int x = 0; x < w; ++x)
      below[x] =
          static_cast<float>(disparity(depth[row + static_cast<std::size_t>(w + x)]));
  const std::uint32_t* id = key.id.data() + row;
  std::uint8_t* const flags = b.flags.data() + row;
  for (int x = 0; x < w; ++x) {
    const bool right = x + 1 < w && continuous(delta[x + 1], delta[x], id[x + 1], id[x]);
    const bool down = y + 1 < h && continuous(below[x], delta[x], id[x + w], id[x]);
    const bool cell =
        right && down && continuous(below[x + 1], delta[x], id[x + w + 1], id[x]);
    flags[x] = static_cast<std::uint8_t>((right ? kRight : 0) | (down ? kDown : 0) |
                                         (cell ? kCell : 0));
  }
}

// Everything the splat needs, for one source row.
void prepare_row(const Frame& key, const WarpEquation& eq, const WarpOptions& opt, int tw,
                 int th, int y, WarpWorkspace::Buffers& b) {
  const int w = key.width(), h = key.height();
  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
  const float* delta = b.delta.data();
  const std::uint8_t* flags = b.flags.data();
  const std::uint32_t* id = key.id.data();
  const float* key_depth = key.depth.data();
  ScatterSample* const scatter = b.scatter.data();
  ResolveSample* const resolve = b.resolve.data();
  const int max_splat = std::clamp(opt.max_splat, 1, 15);
  const int fixed = std::clamp(opt.fixed_splat, 1, 15);
  // Samples this far outside the target still reach into it with their footprints.
  const double margin = std::max(max_splat, fixed) + 0.5 * kMaxFootprint + 1.0;
  int lo = th, hi = 0;
  // The warp equation for the whole row first: a loop without branches, whose divisions
  // overlap (the rest of a sample waits on them).
  thread_local std::vector<double> buffer;
  buffer.resize(11 * static_cast<std::size_t>(w));
  double* qz_row = buffer.data();
  double* iz_row = qz_row + w;
  double* u_row = iz_row + w;
  double* v_row = u_row + w;
  double* du_row = v_row + w;
  double* dv_row = du_row + w;
  double* jac_row = dv_row + w;  // 4 per pixel
  double* det_row = jac_row + 4 * static_cast<std::size_t>(w);
  thread_local std::vector<float> inverse;
  inverse.resize(static_cast<std::size_t>(w));
  float* inv_row = inverse.data();
  const double v1 = y + 0.5;
  const double c0 = eq.h[0][1] * v1 + eq.h[0][2], c1 = eq.h[1][1] * v1 + eq.h[1][2],
               c2 = eq.h[2][1] * v1 + eq.h[2][2];
  for (int x = 0; x < w; ++x) {
    const double d = delta[row + static_cast<std::size_t>(x)];
    const double u1 = x + 0.5;
    const double qx = eq.h[0][0] * u1 + c0 + d * eq.e[0];
    const double qy = eq.h[1][0] * u1 + c1 + d * eq.e[1];
    const double qz = eq.h[2][0] * u1 + c2 + d * eq.e[2];
    const double iz = 1.0 / qz;
    qz_row[x] = qz;
    iz_row[x] = iz;
    u_row[x] = qx * iz;
    v_row[x] = qy * iz;
  }
  // The surface's disparity slope in the source, from neighbours on the same surface
  // only; none (an isolated pixel, the background) means fronto-parallel.
  for (int x = 0; x < w; ++x) {
    const std::size_t i = row + static_cast<std::size_t>(x);
    auto slope_along = [&](bool has_lo, std::size_t lo_i, bool has_hi, std::size_t hi_i,
                           std::uint8_t bit) {
      bool a = has_lo && (flags[lo_i] & bit);
      bool c = has_hi && (flags[i] & bit);
      if (!(a && c) && has_lo && has_hi && id[lo_i] == id[i] && id[hi_i] == id[i]) {
        // Three in a row on one plane (1 / z is affine there): a grazing floor whose
        // rows differ by more than kContinuity is still one surface.
        const double d_lo = static_cast<double>(delta[i]) - delta[lo_i],
                     d_hi = static_cast<double>(delta[hi_i]) - delta[i];
        a = c = d_lo * d_hi > 0 &&
                std::abs(d_hi - d_lo) <= 0.1 * std::max(std::abs(d_lo), std::abs(d_hi));
      }
      if (a && c) return 0.5 * (static_cast<double>(delta[hi_i]) - delta[lo_i]);
      if (c) return static_cast<double>(delta[hi_i]) - delta[i];
      if (a) return static_cast<double>(delta[i]) - delta[lo_i];
      return 0.0;
    };
    double du = 0, dv = 0;
    if (delta[i] > 0) {
      du = slope_along(x > 0, i - 1, x + 1 < w, i + 1, kRight);
      dv = slope_along(y > 0, i - static_cast<std::size_t>(w), y + 1 < h,
                       i + static_cast<std::size_t>(w), kDown);
    }
    du_row[x] = du;
    dv_row[x] = dv;
  }
  // The Jacobian of (u2, v2) along the surface: d q / d u1 = H e_u + (d delta / d u1) e.
  for (int x = 0; x < w; ++x) {
    const double iz = iz_row[x], u2 = u_row[x], v2 = v_row[x], du = du_row[x],
                 dv = dv_row[x];
    const double qu0 = eq.h[0][0] + du * eq.e[0], qu1 = eq.h[1][0] + du * eq.e[1],
                 qu2 = eq.h[2][0] + du * eq.e[2];
    const double qv0 = eq.h[0][1] + dv * eq.e[0], qv1 = eq.h[1][1] + dv * eq.e[1],
                 qv2 = eq.h[2][1] + dv * eq.e[2];
    double* j = jac_row + 4 * static_cast<std::size_t>(x);
    j[0] = (qu0 - u2 * qu2) * iz;
    j[1] = (qv0 - u2 * qv2) * iz;
    j[2] = (qu1 - v2 * qu2) * iz;
    j[3] = (qv1 - v2 * qv2) * iz;
    det_row[x] = j[0] * j[3] - j[1] * j[2];
  }
  for (int x = 0; x < w; ++x) inv_row[x] = 1.0f / static_cast<float>(det_row[x]);

  for (int x = 0; x < w; ++x) {
    const std::size_t i = row + static_cast<std::size_t>(x);
    ScatterSample& s = scatter[i];
    ResolveSample& r = resolve[i];
    s.mx = 0;
    const double d = delta[i];
    if (!(qz_row[x] > kMinQz)) continue;  // behind the destination camera (or NaN)
    const double iz = iz_row[x];
    const double u2 = u_row[x], v2 = v_row[x];
    if (!(u2 > -margin && u2 < tw + margin && v2 > -margin && v2 < th + margin)) continue;
    const double* j = jac_row + 4 * static_cast<std::size_t>(x);
    const double j00 = j[0], j01 = j[1], j10 = j[2], j11 = j[3], det = det_row[x];
    // A folded footprint: the surface faces away from the destination (it shows its other
    // side, shaded differently); the destination must trace it.
    if (!(det > 1e-12)) continue;
    const float inv = inv_row[x];
    const float i00 = static_cast<float>(j11) * inv, i01 = static_cast<float>(-j01) * inv;
    const float i10 = static_cast<float>(-j10) * inv, i11 = static_cast<float>(j00) * inv;
    const double du = du_row[x], dv = dv_row[x];
    const double qu2 = eq.h[2][0] + du * eq.e[2], qv2 = eq.h[2][1] + dv * eq.e[2];

    // The splat: the pixels whose centres the sample's footprint (the bounding box of the
    // source pixel's image, a little widened so that neighbouring footprints leave no
    // gaps) contains, and always the pixel under the sample itself. Beyond max_splat
    // pixels on an axis, the rest of the footprint only holds back farther surfaces.
    int x0, y0, mx, my, fx0, fy0, fx, fy;
    const int ui = floor_int(u2), vi = floor_int(v2);
    if (opt.splat == SplatSize::Adaptive) {
      const double hx =
          0.5 * std::min(std::abs(j00) + std::abs(j01), 2.0 * kMaxFootprint) +
          kFootprintSlack;
      const double hy =
          0.5 * std::min(std::abs(j10) + std::abs(j11), 2.0 * kMaxFootprint) +
          kFootprintSlack;
      auto axis = [&](double c, int ci, double half, int& first, int& count, int& ffirst,
                      int& fcount) {
        ffirst = std::min(ceil_int(c - half - 0.5), ci);
        const int last = std::max(floor_int(c + half - 0.5), ci);
        fcount = last - ffirst + 1;
        if (fcount > kMaxFootprint) {
          ffirst = floor_int(c - 0.5 * kMaxFootprint + 0.5);
          fcount = kMaxFootprint;
        }
        if (fcount <= max_splat) {
          first = ffirst;
          count = fcount;
        } else {
          first = floor_int(c - 0.5 * max_splat + 0.5);
          count = max_splat;
        }
        if (!opt.depth_test) {  // without a depth test a footprint could not hold back
                                // anything
          ffirst = first;
          fcount = count;
        }
      };
      axis(u2, ui, hx, x0, mx, fx0, fx);
      axis(v2, vi, hy, y0, my, fy0, fy);
    } else {
      mx = my = fx = fy = fixed;
      x0 = fx0 = floor_int(u2 - 0.5 * fixed + 0.5);
      y0 = fy0 = floor_int(v2 - 0.5 * fixed + 0.5);
    }
    // Destination inverse depth delta2 = delta / q.z and its gradient per destination
    // pixel: the row vector d delta2 / d(u1, v1) times J^-1.
    const double d2 = d * iz;
    const float d2u = static_cast<float>((du - d2 * qu2) * iz);
    const float d2v = static_cast<float>((dv - d2 * qv2) * iz);
    const float gu = d2u * i00 + d2v * i10, gv = d2u * i01 + d2v * i11;

    s.u = static_cast<float>(u2);
    s.v = static_cast<float>(v2);
    s.delta = static_cast<float>(d2);
    s.gu = gu;
    s.gv = gv;
    s.x0 = static_cast<std::int16_t>(x0);
    s.y0 = static_cast<std::int16_t>(y0);
    s.fx0 = static_cast<std::int16_t>(fx0);
    s.fy0 = static_cast<std::int16_t>(fy0);
    s.mx = static_cast<std::uint8_t>(mx);
    s.my = static_cast<std::uint8_t>(my);
    s.fx = static_cast<std::uint8_t>(fx);
    s.fy = static_cast<std::uint8_t>(fy);
    lo = std::min(lo, static_cast<int>(s.fy0));
    hi = std::max(hi, s.fy0 + fy);
    r.ji[0] = i00;
    r.ji[1] = i01;
    r.ji[2] = i10;
    r.ji[3] = i11;
    r.depth = d > 0 ? static_cast<float>(qz_row[x] * static_cast<double>(key_depth[i]))
                    : kInf;  // z2 = q.z z1
  }
  b.row_lo[static_cast<std::size_t>(y)] = lo;
  b.row_hi[static_cast<std::size_t>(y)] = hi;
}

// Visits the source in order and keeps, per destination pixel of rows [y_lo, y_hi), the
// winning sample. Each band sees every sample in the same order, so the result does not
// depend on how the rows are shared among threads.
void scatter_band(const Traversal& order, int sw, int tw, int y_lo, int y_hi,
                  const WarpOptions& opt, WarpWorkspace::Buffers& b) {
  const ScatterSample* samples = b.scatter.data();
  Candidate* best = b.best.data();
  const bool depth_test = opt.depth_test;
  const DepthTolerance tolerance =
      opt.tolerance;  // locals: the candidates' float stores could alias them
  for (int k = 0; k < order.count; ++k) {
    const Sheet& sheet = order.sheets[static_cast<std::size_t>(k)];
    for (int y = sheet.y_begin; y != sheet.y_end; y += sheet.y_step) {
      // Rows whose footprints all miss the band are skipped whole.
      if (b.row_lo[static_cast<std::size_t>(y)] >= y_hi ||
          b.row_hi[static_cast<std::size_t>(y)] <= y_lo)
        continue;
      const ScatterSample* row =
          samples + static_cast<std::size_t>(y) * static_cast<std::size_t>(sw);
      for (int x = sheet.x_begin; x != sheet.x_end; x += sheet.x_step) {
        if (row[x].mx == 0) continue;
        const ScatterSample s = row[x];
        const int ya = std::max<int>(s.fy0, y_lo), yb = std::min<int>(s.fy0 + s.fy, y_hi);
        if (ya >= yb) continue;
        const int xa = std::max<int>(s.fx0, 0), xb = std::min<int>(s.fx0 + s.fx, tw);
        const float slope = std::abs(s.gu) + std::abs(s.gv);
        for (int py = ya; py < yb; ++py) {
          const float dy = static_cast<float>(py) + 0.5f - s.v;
          const bool row_in_splat = py >= s.y0 && py < s.y0 + s.my;
          Candidate* line =
              best + static_cast<std::size_t>(py) * static_cast<std::size_t>(tw);
          for (int px = xa; px < xb; ++px) {
            const float dx = static_cast<float>(px) + 0.5f - s.u;
            const bool footprint = !(row_in_splat && px >= s.x0 && px < s.x0 + s.mx);
            float delta = s.delta + s.gu * dx + s.gv * dy;
            // The plane model only reaches across the splat; never past the eye plane.
            if (!(delta > 0.5f * s.delta)) delta = s.delta;
            Candidate& c = line[px];
            bool take = c.sx < 0 || !depth_test;
            if (!take) {
              if (same_surface_inverse(delta, slope, c.delta, c.slope, tolerance)) {
                // The same surface: a real sample over a mere footprint, else the sample
                // nearest the centre.
                const bool c_footprint = c.sy < 0;
                take = footprint == c_footprint
                           ? dx * dx + dy * dy <= c.dx * c.dx + c.dy * c.dy
                           : !footprint;
              } else {
                take = delta > c.delta;  // the nearer surface
              }
            }
            if (take)
              c = Candidate{delta,
                            slope,
                            dx,
                            dy,
                            static_cast<std::int16_t>(x),
                            static_cast<std::int16_t>(footprint ? -1 - y : y)};
          }
        }
      }
    }
  }
}

V3f interpolate_color(const Frame& key, const V3f* color, const float* delta,
                      const std::uint8_t* flags, int x, int y, float ox, float oy) {
  const int w = key.width(), h = key.height();
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                        static_cast<std::size_t>(x);
  // Offsets below a thousandth of a pixel are rounding (no motion): keep the sample
  // itself, bit for bit.
  if (std::abs(ox) < 1e-3f) ox = 0.0f;
  if (std::abs(oy) < 1e-3f) oy = 0.0f;
  if (ox == 0.0f && oy == 0.0f) return color[i];
  ox = std::clamp(ox, -2.0f, 2.0f);
  oy = std::clamp(oy, -2.0f, 2.0f);
  // In pixel-index units (centres at integers); the cell's corner and the weights.
  const int cx = static_cast<int>(ox + 3.0f) - 3,
            cy = static_cast<int>(oy + 3.0f) - 3;  // floor for |o| <= 2
  const float fx = ox - static_cast<float>(cx), fy = oy - static_cast<float>(cy);
  const int x0 = x + cx, y0 = y + cy;
  if (cx >= -1 && cy >= -1 && cx <= 0 && cy <= 0 && x0 >= 0 && y0 >= 0 &&
      (flags[static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) +
             static_cast<std::size_t>(x0)] &
       kCell)) {
    // The cell holds the sample and lies on its surface: plain bilinear.
    const V3f* c = color + static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) +
                   static_cast<std::size_t>(x0);
    const V3f top = c[0] + (c[1] - c[0]) * fx;
    const V3f bottom = c[w] + (c[w + 1] - c[w]) * fx;
    return top + (bottom - top) * fy;
  }
  V3f sum(0, 0, 0);
  float weight = 0;
  const std::uint32_t own = key.id[i];
  const float own_delta = delta[i];
  for (int j = 0; j < 2; ++j) {
    const int yy = y0 + j;
    if (yy < 0 || yy >= h) continue;
    const float wy = j ? fy : 1.0f - fy;
    for (int k = 0; k < 2; ++k) {
      const int xx = x0 + k;
      if (xx < 0 || xx >= w) continue;
      const float wgt = wy * (k ? fx : 1.0f - fx);
      if (wgt <= 0.0f) continue;
      const std::size_t n = static_cast<std::size_t>(yy) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(xx);
      if (!continuous(delta[n], own_delta, key.id[n], own)) continue;
      sum += color[n] * wgt;
      weight += wgt;
    }
  }
  if (!(weight > 1e-4f)) return color[i];
  return sum * (1.0f / weight);
}

}  // namespace

namespace {
void shade_rows(const Frame& key, const RetexturedObjects& retex,
                const WarpOptions& options, V3f* shading) {
  const int sw = key.width(), sh = key.height();
  parallel_for(sh, std::max(1, options.threads), [&](int y) {
    for (int x = 0; x < sw; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(sw) +
                            static_cast<std::size_t>(x);
      const Material* m = retex[key.id[i]];
      shading[i] =
          m && std::isfinite(key.depth[i])
              ? demodulate(key.color[i],
                           primary_albedo(*m, key.camera, x + 0.5, y + 0.5, key.depth[i],
                                          key.normal[i], options.prefilter_textures))
              : key.color[i];
    }
  });
  if (!retex.any_image() || !options.image_albedo) return;
  // Image maps: the albedo of the keyframe's own primary rays, then the same division.
  Plane<V3f> albedo(sw, sh, V3f(1, 1, 1));
  options.image_albedo(key.camera, key.id, nullptr, albedo);
  parallel_for(sh, std::max(1, options.threads), [&](int y) {
    for (int x = 0; x < sw; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(sw) +
                            static_cast<std::size_t>(x);
      if (retex.image(key.id[i]) && std::isfinite(key.depth[i]))
        shading[i] = demodulate(key.color[i], albedo[i]);
    }
  });
}
}  // namespace

void warp_shading(const Frame& key, const WarpOptions& options, Plane<V3f>& shading) {
  if (shading.width() != key.width() || shading.height() != key.height())
    shading = Plane<V3f>(key.width(), key.height());
  const RetexturedObjects retex(options.textures);
  if (retex.empty()) {
    shading = key.color;
    return;
  }
  shade_rows(key, retex, options, shading.data());
}

void apply_albedo(Plane<V3f>& color, const Camera& camera, const Plane<float>& depth,
                  const Plane<V3f>& normal, const Plane<std::uint32_t>& id,
                  const WarpOptions& options, const Plane<std::uint8_t>* mask) {
  const RetexturedObjects retex(options.textures);
  if (retex.empty()) return;
  const int w = color.width(), h = color.height();
  // Image maps: the albedo of this camera's primary rays (warps carried their shading
  // only when the keyframes' was demodulated the same way: warp_shading with
  // image_albedo).
  Plane<V3f> image;
  if (retex.any_image() && options.image_albedo) {
    image = Plane<V3f>(w, h, V3f(1, 1, 1));
    options.image_albedo(camera, id, mask, image);
  }
  parallel_for(h, std::max(1, options.threads), [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(x);
      if (mask && (*mask)[i]) continue;
      if (const Material* m = retex[id[i]]; m && std::isfinite(depth[i]))
        color[i] *= primary_albedo(*m, camera, x + 0.5, y + 0.5, depth[i], normal[i],
                                   options.prefilter_textures);
      else if (!image.empty() && retex.image(id[i]) && std::isfinite(depth[i]))
        color[i] *= image[i];
    }
  });
}

WarpedImage warp(const Frame& key, const Camera& target, const WarpOptions& options) {
  WarpedImage out;
  warp(key, target, out, options, nullptr);
  return out;
}

void warp(const Frame& key, const Camera& target, WarpedImage& out,
          const WarpOptions& options, WarpWorkspace* workspace) {
  const int sw = key.width(), sh = key.height();
  const int tw = target.width, th = target.height;
  // Pixel coordinates travel as 16-bit integers.
  if (sw > 30000 || sh > 30000 || tw > 30000 || th > 30000)
    throw std::invalid_argument("warp: image larger than 30000 pixels");
  if (key.depth.width() != sw || key.depth.height() != sh || key.color.width() != sw ||
      key.id.width() != sw || key.material.width() != sw || key.normal.width() != sw)
    throw std::invalid_argument(
        "warp: the keyframe's planes differ from its camera's size");
  WarpWorkspace local;
  WarpWorkspace::Buffers& b = *(workspace ? workspace : &local)->buffers;
  const std::size_t sn = static_cast<std::size_t>(sw) * static_cast<std::size_t>(sh);
  const std::size_t tn = static_cast<std::size_t>(tw) * static_cast<std::size_t>(th);
  b.scatter.resize(sn);
  b.resolve.resize(sn);
  b.delta.resize(sn);
  b.flags.resize(sn);
  b.row_lo.resize(static_cast<std::size_t>(sh));
  b.row_hi.resize(static_cast<std::size_t>(sh));
  b.best.resize(tn);
  const int threads = std::max(1, options.threads);

  const WarpEquation eq = warp_equation(key.camera, target);
  const Traversal order = traversal(epipole(key.camera, target), sw, sh, options.order);

  parallel_for(sh, threads, [&](int y) { continuity_row(key, y, b); });
  parallel_for(sh, threads, [&](int y) { prepare_row(key, eq, options, tw, th, y, b); });
  const int bands = std::min(threads, th);
  parallel_for(bands, bands, [&](int band) {
    const int lo = th * band / bands, hi = th * (band + 1) / bands;
    std::fill(b.best.begin() + static_cast<std::ptrdiff_t>(lo) * tw,
              b.best.begin() + static_cast<std::ptrdiff_t>(hi) * tw,
              Candidate{0, 0, 0, 0, -1, 0});
    scatter_band(order, sw, tw, lo, hi, options, b);
  });

  // Re-textured surfaces warp their shading: the source colour divided by the albedo the
  // tracer gave each sample (recomputed from the keyframe's G-buffer).
  const RetexturedObjects retex(options.textures);
  const V3f* source_color = key.color.data();
  if (!retex.empty()) {
    if (key.shading.width() == sw && key.shading.height() == sh) {
      source_color = key.shading.data();
    } else {
      b.shading.resize(sn);
      shade_rows(key, retex, options, b.shading.data());
      source_color = b.shading.data();
    }
  }

  out.camera = target;
  ensure(out.color, tw, th);
  ensure(out.depth, tw, th);
  ensure(out.depth_slope, tw, th);
  ensure(out.id, tw, th);
  ensure(out.material, tw, th);
  ensure(out.normal, tw, th);
  ensure(out.confidence, tw, th);
  ensure(out.covered, tw, th);
  std::vector<std::size_t> row_counts(static_cast<std::size_t>(th), 0);
  // Raw pointers: the planes' byte stores could otherwise alias their own data pointers,
  // which the compiler would reload after every one.
  struct Out {
    V3f* color;
    float *depth, *slope, *confidence;
    std::uint32_t* id;
    std::uint8_t *material, *covered;
    V3f* normal;
  } const o{out.color.data(),      out.depth.data(), out.depth_slope.data(),
            out.confidence.data(), out.id.data(),    out.material.data(),
            out.covered.data(),    out.normal.data()};
  struct In {
    const V3f* color;
    const std::uint32_t* id;
    const std::uint8_t* material;
    const V3f* normal;
    const Candidate* best;
    const ResolveSample* resolve;
    const float* delta;
    const std::uint8_t* flags;
  } const in{source_color,  key.id.data(),    key.material.data(), key.normal.data(),
             b.best.data(), b.resolve.data(), b.delta.data(),      b.flags.data()};
  parallel_for(th, threads, [&](int py) {
    std::size_t count = 0;
    const std::size_t row = static_cast<std::size_t>(py) * static_cast<std::size_t>(tw);
    for (int px = 0; px < tw; ++px) {
      const std::size_t t = row + static_cast<std::size_t>(px);
      const Candidate c = in.best[t];
      bool hole = c.sx < 0 || c.sy < 0;  // nothing, or only a footprint
      float ox = 0, oy = 0;
      std::size_t i = 0;
      ResolveSample sample;
      const ResolveSample* r = &sample;
      if (!hole) {
        i = static_cast<std::size_t>(c.sy) * static_cast<std::size_t>(sw) +
            static_cast<std::size_t>(c.sx);
        sample = in.resolve[i];
        // Where the pixel centre lies in the source; a splat reaching past the source's
        // border would only extrapolate there: leave it to the tracer.
        ox = r->ji[0] * c.dx + r->ji[1] * c.dy;
        oy = r->ji[2] * c.dx + r->ji[3] * c.dy;
        const float sx = static_cast<float>(c.sx) + 0.5f + ox,
                    sy = static_cast<float>(c.sy) + 0.5f + oy;
        hole = !(sx >= 0.0f && sy >= 0.0f && sx <= static_cast<float>(sw) &&
                 sy <= static_cast<float>(sh));
      }
      if (hole) {
        // A footprint without a sample still tells where the keyframe saw a surface:
        // the blend must not show a farther one from the other warp there.
        const bool occluder = c.sx >= 0 && c.sy < 0 && c.delta > 0;
        const float z = occluder ? 1.0f / c.delta : kInf;
        o.color[t] = V3f(0, 0, 0);
        o.depth[t] = z;
        o.slope[t] = occluder ? c.slope * z * z : 0.0f;
        o.id[t] = 0;
        o.material[t] = 0;
        o.normal[t] = V3f(0, 0, 0);
        o.confidence[t] = 0;
        o.covered[t] = 0;
        continue;
      }
      ++count;
      if (c.delta > 0) {
        // z at the pixel centre on the sample's inverse-depth plane; exactly z2 at the
        // sample's own position.
        const float z = c.dx == 0.0f && c.dy == 0.0f ? r->depth : 1.0f / c.delta;
        o.depth[t] = z;
        o.slope[t] = c.slope * z * z;
      } else {
        o.depth[t] = kInf;
        o.slope[t] = 0;
      }
      // A warp that remodulates carries image-textured colour as it is (its albedo needs
      // rays, which apply_albedo traces for the blended frame).
      const V3f* from =
          options.remodulate && retex.image(in.id[i]) ? key.color.data() : in.color;
      o.color[t] = interpolate_color(key, from, in.delta, in.flags, c.sx, c.sy, ox, oy);
      if (!retex.empty() && options.remodulate)
        if (const Material* m = retex[in.id[i]]; m && std::isfinite(o.depth[t]))
          o.color[t] *= primary_albedo(*m, target, px + 0.5, py + 0.5, o.depth[t],
                                       in.normal[i], options.prefilter_textures);
      o.id[t] = in.id[i];
      o.material[t] = in.material[i];
      o.normal[t] = in.normal[i];
      o.confidence[t] = std::min(1.0f, r->ji[0] * r->ji[3] - r->ji[1] * r->ji[2]);
      o.covered[t] = 1;
    }
    row_counts[static_cast<std::size_t>(py)] = count;
  });
  out.covered_count = 0;
  for (std::size_t c : row_counts) out.covered_count += c;
}

}  // namespace wt
