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
// fade has greyed out anyway, at a cost no caller should pay (PatternFilter::kMaxTaps).
}  // namespace

namespace {
// S, the integral from 0 of the square wave of half-period h (inv_period = 0.5 / h): a
// triangle wave between 0 and h of period 2h.
inline double wave_integral(double y, double h, double inv_period) {
  return h - std::abs(y - 2.0 * h * std::floor(y * inv_period) - h);
}
// The wave's value at x (inv_h = 1 / h): even cells are +1.
inline double wave_point(double x, double inv_h) {
  const double cell = std::floor(x * inv_h);
  return 0.5 * cell == std::floor(0.5 * cell) ? 1.0 : -1.0;
}

// The box mean over [x - w/2, x + w/2] (inv_w = 1 / w): the difference of S, or the
// point value where the box is too small for the difference quotient's digits. A
// multiply costs a fifth of a divide, so the reciprocals come from the caller.
inline double wave_box_mean(double x, double h, double inv_h, double inv_period, double w,
                            double inv_w) {
  if (!(w > kPointWidth * h)) return wave_point(x, inv_h);
  return (wave_integral(x + 0.5 * w, h, inv_period) -
          wave_integral(x - 0.5 * w, h, inv_period)) *
         inv_w;
}
}  // namespace

double box_filtered_square_wave(double x, double h, double w) {
  return wave_box_mean(x, h, 1.0 / h, 0.5 / h, w, 1.0 / w);
}

double filtered_square_wave(double x, double h, double w) {
  const double fade = wide_box_fade(h, w);
  return fade > 0.0 ? fade * box_filtered_square_wave(x, h, w) : 0.0;
}

PatternFilter::PatternFilter(const Material& m, const Footprint& f)
    : material_(m), tiles_(m.pattern == Pattern::Tiles) {
  if (!tiles_) return;
  h_ = 0.5 * static_cast<double>(m.pattern_period);
  inv_h_ = 1.0 / h_;
  inv_period_ = 0.5 / h_;
  const V3f w = box_widths(f);
  fade_ = wide_box_fade(h_, w.x) * wide_box_fade(h_, w.y) * wide_box_fade(h_, w.z);
  const float widths[3] = {w.x, w.y, w.z};
  const float along_x[3] = {f.dpdx.x, f.dpdx.y, f.dpdx.z};
  const float along_y[3] = {f.dpdy.x, f.dpdy.y, f.dpdy.z};
  const double point = kPointWidth * h_;
  taps_ =
      (w.x > point || w.y > point || w.z > point) ? std::clamp(f.taps, 1, kMaxTaps) : 1;
  for (int a = 0; a < 3; ++a) {
    // Where every tap's box lies inside one cell the filtered wave is the cell's value.
    reach_[a] = 0.5 * (std::abs(static_cast<double>(along_x[a])) +
                       std::abs(static_cast<double>(along_y[a])) +
                       static_cast<double>(widths[a]));
    dx_[a] = along_x[a];
    dy_[a] = along_y[a];
    box_[a] = static_cast<double>(widths[a]) / taps_;
    inv_box_[a] = 1.0 / box_[a];
    half_box_[a] = 0.5 * box_[a];
    point_[a] = !(box_[a] > point);
  }
  // An axis the footprint does not extend along (the floor's y) has one value for every
  // tap.
  flat_y_ = f.dpdx.y == 0.0f && f.dpdy.y == 0.0f;
  for (int i = 0; i < taps_; ++i) offsets_[i] = (i + 0.5) / taps_ - 0.5;
}

void PatternFilter::box_means(const double* __restrict q, int count, int axis,
                              double* __restrict out) const {
  if (point_[axis]) {
    for (int k = 0; k < count; ++k) out[k] = wave_point(q[k], inv_h_);
    return;
  }
  const double h = h_, ip = inv_period_, half = half_box_[axis], inv = inv_box_[axis];
  for (int k = 0; k < count; ++k)
    out[k] =
        (wave_integral(q[k] + half, h, ip) - wave_integral(q[k] - half, h, ip)) * inv;
}

V3f PatternFilter::albedo(const V3f& p) const {
  V3f out;
  albedos(&p, 1, &out);
  return out;
}

void PatternFilter::albedos(const V3f* p, int count, V3f* out) const {
  const Material& m = material_;
  count = std::clamp(count, 0, kMaxPoints);
  if (!tiles_) {
    for (int s = 0; s < count; ++s) out[s] = m.diffuse;
    return;
  }
  // A checkerboard of cubes half a period wide, in all three world axes (on the floor the
  // y factor is constant): the product of three square waves, +1 on the diffuse cells. A
  // box filter is separable, so the filtered pattern is the product of the three
  // filtered waves, and the albedo the mix of the two colours by it.
  double v[kMaxPoints] = {};
  int tapped[kMaxPoints];
  int nt = 0;
  for (int s = 0; s < count; ++s) {
    const double centre[3] = {p[s].x, p[s].y, p[s].z};
    auto one_cell = [&](int a) {
      return std::floor((centre[a] - reach_[a]) * inv_h_) ==
             std::floor((centre[a] + reach_[a]) * inv_h_);
    };
    // Where every tap's box lies inside one cell along each axis the filtered wave is
    // the cell's value (the box mean of a constant): most samples on the near floor, and
    // the sixteen small ones of a refined pixel away from the tile edges.
    if (fade_ == 1.0 && one_cell(0) && one_cell(1) && one_cell(2))
      v[s] = wave_point(centre[0], inv_h_) * wave_point(centre[1], inv_h_) *
             wave_point(centre[2], inv_h_);
    else if (fade_ > 0.0)
      tapped[nt++] = s;
  }
  if (nt > 0) {
    // The taps' centres of every point, then each axis' box means over all at once.
    const int n = taps_, per = n * n, total = nt * per;
    constexpr int kMax = kMaxPoints * kMaxTaps * kMaxTaps;
    double qx[kMax], qy[kMax], qz[kMax], bx[kMax], by[kMax], bz[kMax];
    for (int t = 0; t < nt; ++t) {
      const V3f& c = p[tapped[t]];
      const double centre[3] = {c.x, c.y, c.z};
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double oi = offsets_[i], oj = offsets_[j];
          const int k = t * per + j * n + i;
          qx[k] = centre[0] + oi * dx_[0] + oj * dy_[0];
          qy[k] = centre[1] + oi * dx_[1] + oj * dy_[1];
          qz[k] = centre[2] + oi * dx_[2] + oj * dy_[2];
        }
    }
    box_means(qx, total, 0, bx);
    box_means(qz, total, 2, bz);
    if (!flat_y_) box_means(qy, total, 1, by);
    for (int t = 0; t < nt; ++t) {
      double sum = 0.0;
      const int first = t * per;
      if (flat_y_) {
        const double cy = p[tapped[t]].y;
        double fy;
        box_means(&cy, 1, 1, &fy);
        for (int k = 0; k < per; ++k) sum += bx[first + k] * fy * bz[first + k];
      } else {
        for (int k = 0; k < per; ++k)
          sum += bx[first + k] * by[first + k] * bz[first + k];
      }
      v[tapped[t]] = sum * (fade_ / per);
    }
  }
  for (int s = 0; s < count; ++s) {
    const auto a = static_cast<float>(0.5 * (1.0 + v[s]));
    out[s] = m.diffuse * a + m.pattern_color * (1.0f - a);
  }
}

V3f albedo_at(const Material& m, const V3f& p, const Footprint& f) {
  if (m.pattern != Pattern::Tiles) return m.diffuse;
  return PatternFilter(m, f).albedo(p);
}

V3f pattern_point(const Material& m, const V3f& p, const V3f& facing_normal) {
  return m.pattern == Pattern::None ? p : p - facing_normal * (1e-3f * m.pattern_period);
}

V3f mean_albedo(const Material& m) {
  if (m.pattern == Pattern::Tiles) return (m.diffuse + m.pattern_color) * 0.5f;
  return m.diffuse;
}

}  // namespace wt
