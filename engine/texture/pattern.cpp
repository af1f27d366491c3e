#include "engine/texture/pattern.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

namespace {
// Widths below this share of a tile are point samples: the closed form's difference
// quotient loses its digits there, and a footprint that small covers no edge anyway.
constexpr double kPointWidth = 1e-6;
// 1 up to two periods, then smoothly to 0 at four: what a box wider than two periods
// leaves is at most h / w of the contrast, the box's own aliasing rather than detail.
double wide_box_fade(double h, double w) {
  const double period = 2.0 * h;
  if (!(w < 4.0 * period)) return 0.0;  // also NaN
  if (w <= 2.0 * period) return 1.0;
  const double s = (4.0 * period - w) / (2.0 * period);
  return s * s * (3.0 - 2.0 * s);
}

// The parallelogram is cut into f.taps x f.taps, each part filtered by the box of its own
// widths: a sheared or rotated footprint then keeps close to its shape instead of its
// bounding box's (what the reference's sub-pixel samples add up to).
// 2 x 2 raised the floor's PSNR against the reference on atrium frame 100 (320x240,
// unfiltered) from 31.7 to 35.4 dB; 4 x 4 gave 37.2 for four times the pattern's cost,
// but with the coverage antialiasing 4 x 4 moves primary samples away from the
// reference's (whose sub-samples take 2 x 2): 1.264 % above 1 JND against 1.114 %
// (frames 0-49, 320x240, trace). More than 8 x 8 (64 boxes a sample) is a footprint the
// fade has greyed out anyway, at a cost no caller should pay.
constexpr int kMaxTaps = 8;
}  // namespace

namespace {
// The square wave of half-period h with its reciprocals, computed once per pattern: the
// waves are evaluated up to 16 samples x 4 taps x 3 axes per pixel (the reference's
// samples, engine/texture/retexture.cpp; 16 taps at the hits of mirror and glass rays),
// and a multiply costs a fifth of a divide.
struct SquareWave {
  double h, inv_h, inv_period;
  explicit SquareWave(double half) : h(half), inv_h(1.0 / half), inv_period(0.5 / half) {}
  // S, the integral of the wave from 0: a triangle wave between 0 and h of period 2h.
  double integral(double y) const {
    return h - std::abs(y - 2.0 * h * std::floor(y * inv_period) - h);
  }
  double point(double x) const {
    const double cell = std::floor(x * inv_h);
    return 0.5 * cell == std::floor(0.5 * cell) ? 1.0 : -1.0;  // even cells are +1
  }
  // The mean over a box of width w (inv_w = 1 / w) centred on x.
  double box_mean(double x, double w, double inv_w) const {
    if (!(w > kPointWidth * h)) return point(x);
    return (integral(x + 0.5 * w) - integral(x - 0.5 * w)) * inv_w;
  }
  double box_mean(double x, double w) const { return box_mean(x, w, 1.0 / w); }
};
}  // namespace

double box_filtered_square_wave(double x, double h, double w) {
  return SquareWave(h).box_mean(x, w);
}

double filtered_square_wave(double x, double h, double w) {
  const double fade = wide_box_fade(h, w);
  return fade > 0.0 ? fade * box_filtered_square_wave(x, h, w) : 0.0;
}

V3f albedo_at(const Material& m, const V3f& p, const Footprint& f) {
  if (m.pattern != Pattern::Tiles) return m.diffuse;
  // A checkerboard of cubes half a period wide, in all three world axes (on the floor the
  // y factor is constant): the product of three square waves, +1 on the diffuse cells. A
  // box filter is separable, so the filtered pattern is the product of the three
  // filtered waves, and the albedo the mix of the two colours by it.
  const double h = 0.5 * static_cast<double>(m.pattern_period);
  const SquareWave wave(h);
  const V3f w = box_widths(f);
  const double fade =
      wide_box_fade(h, w.x) * wide_box_fade(h, w.y) * wide_box_fade(h, w.z);
  double v = 0.0;
  // Where every tap's box lies inside one cell along each axis the filtered wave is the
  // cell's value (the box mean of a constant): most samples on the near floor, and the
  // sixteen small ones of a refined pixel away from the tile edges.
  auto one_cell = [&](float centre, float a, float b, float width) {
    const double reach =
        0.5 * (std::abs(static_cast<double>(a)) + std::abs(static_cast<double>(b)) +
               static_cast<double>(width));
    return std::floor((centre - reach) * wave.inv_h) ==
           std::floor((centre + reach) * wave.inv_h);
  };
  if (fade == 1.0 && one_cell(p.x, f.dpdx.x, f.dpdy.x, w.x) &&
      one_cell(p.y, f.dpdx.y, f.dpdy.y, w.y) && one_cell(p.z, f.dpdx.z, f.dpdy.z, w.z)) {
    v = wave.point(p.x) * wave.point(p.y) * wave.point(p.z);
  } else if (fade > 0.0) {
    const double point = kPointWidth * h;
    const int n =
        (w.x > point || w.y > point || w.z > point) ? std::clamp(f.taps, 1, kMaxTaps) : 1;
    const double sx = static_cast<double>(w.x) / n, sy = static_cast<double>(w.y) / n,
                 sz = static_cast<double>(w.z) / n;
    const double ix = 1.0 / sx, iy = 1.0 / sy, iz = 1.0 / sz;
    // An axis the footprint does not extend along (the floor's y) has one value for
    // every tap.
    const bool flat_y = f.dpdx.y == 0.0f && f.dpdy.y == 0.0f;
    const double fy = flat_y ? wave.box_mean(p.y, sy, iy) : 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double oi = (i + 0.5) / n - 0.5, oj = (j + 0.5) / n - 0.5;
        const double qx = p.x + oi * f.dpdx.x + oj * f.dpdy.x,
                     qz = p.z + oi * f.dpdx.z + oj * f.dpdy.z;
        const double y_factor =
            flat_y ? fy : wave.box_mean(p.y + oi * f.dpdx.y + oj * f.dpdy.y, sy, iy);
        v += wave.box_mean(qx, sx, ix) * y_factor * wave.box_mean(qz, sz, iz);
      }
    v *= fade / (n * n);
  }
  const auto a = static_cast<float>(0.5 * (1.0 + v));
  return m.diffuse * a + m.pattern_color * (1.0f - a);
}

V3f pattern_point(const Material& m, const V3f& p, const V3f& facing_normal) {
  return m.pattern == Pattern::None ? p : p - facing_normal * (1e-3f * m.pattern_period);
}

V3f mean_albedo(const Material& m) {
  if (m.pattern == Pattern::Tiles) return (m.diffuse + m.pattern_color) * 0.5f;
  return m.diffuse;
}

}  // namespace wt
