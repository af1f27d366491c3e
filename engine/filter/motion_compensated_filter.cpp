#include "engine/filter/motion_compensated_filter.hpp"

#include "engine/scene/error.hpp"
#include "engine/scene/scene.hpp"
#include "engine/trace/parallel.hpp"
#include "engine/warp/warp_equation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace wt {

namespace {

constexpr int kMaxRadius = 4;     // 9 taps
constexpr double kMinQz = 1e-6;   // as in the warp: q.z = z2 / z1 must be positive
constexpr float kInf = std::numeric_limits<float>::infinity();

bool is_background(float depth) { return !(depth < kInf); }  // +inf (and NaN) depth

// Gaussian weights w[k] = exp(-k^2 / (2 sigma^2)) for k = 0..radius (not normalised: every
// use renormalises over the taps that exist).
std::array<float, kMaxRadius + 1> gaussian(int radius, float sigma) {
  std::array<float, kMaxRadius + 1> w{};
  for (int k = 0; k <= radius; ++k) {
    const double x = static_cast<double>(k) / static_cast<double>(sigma);
    w[static_cast<std::size_t>(k)] = static_cast<float>(std::exp(-0.5 * x * x));
  }
  return w;
}

// The smaller in magnitude of the two one-sided depth differences at a pixel along one
// axis, among neighbours that are not background: the surface's own slope, not the jump
// at a silhouette next door.
float slope(const Plane<float>& depth, int x, int y, int dx, int dy) {
  const float own = depth(x, y);
  float best = kInf;
  const int xs[2] = {x - dx, x + dx}, ys[2] = {y - dy, y + dy};
  for (int s = 0; s < 2; ++s) {
    if (xs[s] < 0 || ys[s] < 0 || xs[s] >= depth.width() || ys[s] >= depth.height()) continue;
    const float d = depth(xs[s], ys[s]);
    if (is_background(d)) continue;
    best = std::min(best, std::abs(d - own));
  }
  return best < kInf ? best : 0.0f;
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
  if (w < 1 || h < 1) throw Error("filter_frame: frame " + std::to_string(f.index) + " has an empty camera");
  if (!fits(f.color) || !fits(f.depth) || !fits(f.id) || (centre && !fits(f.material)))
    throw Error("filter_frame: frame " + std::to_string(f.index) + " has planes of another size than its camera");
}

int temporal_radius(const FilterOptions& o, std::uint8_t material) {
  int taps = o.temporal_taps;
  const auto m = static_cast<MaterialClass>(material);
  if (m == MaterialClass::Mirror || m == MaterialClass::Glass) taps = std::min(taps, o.specular_temporal_taps);
  if (m == MaterialClass::Glossy) taps = std::min(taps, o.glossy_temporal_taps);
  return taps / 2;
}

}  // namespace

void validate(const FilterOptions& o) {
  auto odd = [](int taps, const char* name) {
    if (taps < 1 || taps > 2 * kMaxRadius + 1 || taps % 2 == 0)
      throw Error(std::string("filter: ") + name + " must be odd, 1 to 9 (got " + std::to_string(taps) + ")");
  };
  odd(o.spatial_taps, "spatial_taps");
  odd(o.temporal_taps, "temporal_taps");
  odd(o.specular_temporal_taps, "specular_temporal_taps");
  odd(o.glossy_temporal_taps, "glossy_temporal_taps");
  if (!(o.sigma_space > 0.0f) || !std::isfinite(o.sigma_space)) throw Error("filter: sigma_space must be finite and > 0");
  if (!(o.sigma_time > 0.0f) || !std::isfinite(o.sigma_time)) throw Error("filter: sigma_time must be finite and > 0");
  if (!(o.depth_tolerance >= 0.0f) || !std::isfinite(o.depth_tolerance))
    throw Error("filter: depth_tolerance must be finite and >= 0");
  if (o.threads < 1) throw Error("filter: threads must be >= 1");
}

std::size_t filter_working_set_bytes(int width, int height) {
  const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
  return 3 * n * sizeof(V3f);  // temporal, horizontal and the output
}

Plane<V3f> filter_frame(std::span<const Frame* const> window, int centre, const FilterOptions& options) {
  Plane<V3f> out;
  filter_frame(window, centre, options, out, nullptr);
  return out;
}

void filter_frame(std::span<const Frame* const> window, int centre, const FilterOptions& options, Plane<V3f>& out,
                  FilterWorkspace* workspace) {
  validate(options);
  if (centre < 0 || static_cast<std::size_t>(centre) >= window.size() || !window[static_cast<std::size_t>(centre)])
    throw Error("filter_frame: the centre frame is missing from the window");
  const Frame& c = *window[static_cast<std::size_t>(centre)];
  check_frame(c, true);
  const int w = c.width(), h = c.height();
  using Variant = FilterOptions::Variant;
  const int radius = options.variant == Variant::SpatialOnly ? 0 : options.temporal_taps / 2;

  // The neighbours, index k - 1 for offset -k (before) and +k (after); null where missing.
  std::array<Neighbour, kMaxRadius> before{}, after{};
  for (int k = 1; k <= radius; ++k) {
    const auto slot = static_cast<std::size_t>(k - 1);
    const long lo = static_cast<long>(centre) - k, hi = static_cast<long>(centre) + k;
    const Frame* b = lo >= 0 ? window[static_cast<std::size_t>(lo)] : nullptr;
    const Frame* a = hi < static_cast<long>(window.size()) ? window[static_cast<std::size_t>(hi)] : nullptr;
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
  if (ws.temporal.width() != w || ws.temporal.height() != h) ws.temporal = Plane<V3f>(w, h);
  if (ws.horizontal.width() != w || ws.horizontal.height() != h) ws.horizontal = Plane<V3f>(w, h);
  if (out.width() != w || out.height() != h) out = Plane<V3f>(w, h);
  Plane<V3f>& temporal = ws.temporal;
  Plane<V3f>& horizontal = ws.horizontal;

  // Temporal pass, along each pixel's trajectory.
  parallel_for(h, options.threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      const V3f own = c.color[i];
      const int r = std::min(radius, temporal_radius(options, c.material[i]));
      if (r == 0) {
        temporal[i] = own;
        continue;
      }
      const float z1 = c.depth[i];
      const bool background = is_background(z1);
      const float slack = background ? 0.0f : slope(c.depth, x, y, 1, 0) + slope(c.depth, x, y, 0, 1);
      const double delta = disparity(z1);
      const double u1 = x + 0.5, v1 = y + 0.5;
      float wsum = time_w[0];
      V3f acc = own * time_w[0];
      for (int side = 0; side < 2; ++side) {
        const auto& frames = side == 0 ? before : after;
        for (int k = 1; k <= r; ++k) {
          const auto slot = static_cast<std::size_t>(k - 1);
          const Neighbour& f = frames[slot];
          if (!f.color) break;
          const int fw = f.width, fh = f.height;
          const float tw = time_w[static_cast<std::size_t>(k)];
          if (!compensate) {
            // Without motion compensation: the same pixel, the same surface test.
            if (x >= fw || y >= fh) break;
            const Surface s{background, c.id[i], z1, options.depth_tolerance * z1 + slack};
            const std::size_t j = static_cast<std::size_t>(y) * static_cast<std::size_t>(fw) + static_cast<std::size_t>(x);
            if (!same_surface(s, f, j)) break;
            acc += f.color[j] * tw;
            wsum += tw;
            continue;
          }
          double q[3];
          f.eq.apply(u1, v1, delta, q);
          if (!(q[2] > kMinQz)) break;  // behind the camera
          const double iz = 1.0 / q[2];
          const double u2 = q[0] * iz, v2 = q[1] * iz;
          if (!(u2 >= 0 && u2 < fw && v2 >= 0 && v2 < fh)) break;  // left the image
          // The point's depth there is q.z z1; the texels sit up to a pixel away from it,
          // so the surface's slope widens the test (scaled like the depth).
          const float ratio = static_cast<float>(q[2]);
          const float z2 = background ? kInf : ratio * z1;
          const Surface s{background, c.id[i], z2, options.depth_tolerance * z2 + slack * ratio};
          const double sx = u2 - 0.5, sy = v2 - 0.5;
          const int x0 = static_cast<int>(sx + 1.0) - 1, y0 = static_cast<int>(sy + 1.0) - 1;  // floor: sx, sy >= -0.5
          const float fx = static_cast<float>(sx - x0), fy = static_cast<float>(sy - y0);
          float tap_w = 0.0f;
          V3f tap(0.0f, 0.0f, 0.0f);
          // The four texels without branches on their outcome (they mispredict at edges):
          // a texel outside the image is read clamped and weighted 0.
          for (int t = 0; t < 4; ++t) {
            const int tx = x0 + (t & 1), ty = y0 + (t >> 1);
            const bool inside = tx >= 0 && ty >= 0 && tx < fw && ty < fh;
            const int cx = std::clamp(tx, 0, fw - 1), cy = std::clamp(ty, 0, fh - 1);
            const std::size_t j = static_cast<std::size_t>(cy) * static_cast<std::size_t>(fw) + static_cast<std::size_t>(cx);
            const float d = f.depth[j];
            const bool bg = is_background(d);
            const bool same = s.background ? bg : (!bg && f.id[j] == s.id && std::abs(d - s.depth) <= s.tolerance);
            const float bw = ((t & 1) ? fx : 1.0f - fx) * ((t >> 1) ? fy : 1.0f - fy);
            const float wk = inside && same ? bw : 0.0f;
            tap += f.color[j] * wk;
            tap_w += wk;
          }
          if (tap_w <= 0.0f) break;  // the trajectory is broken: another surface
          acc += tap * tw;
          wsum += tap_w * tw;
        }
      }
      temporal[i] = acc / wsum;
    }
  });

  // Spatial pass: rows, then columns, renormalised where the support leaves the image.
  parallel_for(h, options.threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      V3f acc = temporal(x, y) * space_w[0];
      float wsum = space_w[0];
      for (int k = 1; k <= sr; ++k) {
        const float sw = space_w[static_cast<std::size_t>(k)];
        if (x - k >= 0) {
          acc += temporal(x - k, y) * sw;
          wsum += sw;
        }
        if (x + k < w) {
          acc += temporal(x + k, y) * sw;
          wsum += sw;
        }
      }
      horizontal(x, y) = acc / wsum;
    }
  });
  parallel_for(h, options.threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      V3f acc = horizontal(x, y) * space_w[0];
      float wsum = space_w[0];
      for (int k = 1; k <= sr; ++k) {
        const float sw = space_w[static_cast<std::size_t>(k)];
        if (y - k >= 0) {
          acc += horizontal(x, y - k) * sw;
          wsum += sw;
        }
        if (y + k < h) {
          acc += horizontal(x, y + k) * sw;
          wsum += sw;
        }
      }
      out(x, y) = acc / wsum;
    }
  });
}

}  // namespace wt
