#include "engine/aqm/cortex_transform.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

#include "engine/aqm/probability_summation.hpp"

namespace wt {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFanHalfWidth = kPi / 6.0;  // 30 deg

// The share of each band (index 0..4 = dom 1..5, 5 = base) and of each orientation at
// one frequency. Shared by building and by sizing the bank.
struct BinShares {
  std::array<double, kCortexBands + 1> radial;
  std::array<double, kCortexOrientations> fan;
};

BinShares bin_shares(double fx, double fy) {
  BinShares w{};
  const double rho = std::hypot(fx, fy);
  for (int k = 1; k <= kCortexBands; ++k) w.radial[k - 1] = dom_filter(k, rho);
  w.radial[kCortexBands] = base_filter(rho);
  for (int l = 1; l <= kCortexOrientations; ++l) w.fan[l - 1] = fan_share(l, fx, fy);
  return w;
}

double frequency(int i, int n) {
  return (2 * i <= n ? i : i - n) / static_cast<double>(n);
}

// Calls emit(channel, bin, weight) for every non-zero channel weight, bins in order.
template <class Emit>
void for_each_weight(int width, int height, Emit emit) {
  const int half = width / 2 + 1;
  for (int y = 0; y < height; ++y) {
    const double fy = frequency(y, height);
    for (int x = 0; x < half; ++x) {
      const auto bin = static_cast<std::uint32_t>(y * half + x);
      const BinShares w = bin_shares(x / static_cast<double>(width), fy);
      for (int k = 0; k < kCortexBands; ++k) {
        if (w.radial[k] <= 0) continue;
        for (int l = 0; l < kCortexOrientations; ++l)
          if (w.fan[l] > 0)
            emit(k * kCortexOrientations + l, bin, channel_weight(w.radial[k] * w.fan[l]));
      }
      if (w.radial[kCortexBands] > 0)
        emit(kCortexChannels - 1, bin, channel_weight(w.radial[kCortexBands]));
    }
  }
}

}  // namespace

double smooth_share(double t) {
  // Within 1e-9 of an end the step is within 1e-60 of it: exact 0 keeps the sparse bank
  // free of weights no pixel could ever see.
  if (t <= 1e-9) return 1.0;
  if (t >= 1.0 - 1e-9) return 0.0;
  // I_x(7, 7) = P(Binomial(13, x) >= 7) at x = 1 - t: symmetric, so the two sides of a
  // transition add up to 1, and flat to the 7th order at both ends.
  const double x = 1.0 - t, y = t;
  // sum over j = 7..13 of C(13, j) x^j y^(13 - j), as x^7 times a polynomial in (x, y).
  static constexpr double kBinomial13[] = {1716, 1287, 715, 286, 78, 13, 1};  // j = 7..13
  double x7 = x * x * x;
  x7 *= x7 * x;
  double sum = 0, xp = 1, yp = 1;
  double y_pow[7];
  for (int i = 0; i < 7; ++i, yp *= y) y_pow[i] = yp;
  for (int j = 7; j <= 13; ++j, xp *= x) sum += kBinomial13[j - 7] * xp * y_pow[13 - j];
  return x7 * sum;
}

double channel_weight(double share) {
  return share > 0 ? std::pow(share, 1.0 / kPsychometricSlope) : 0.0;
}

double mesa(double rho, double h) {
  const double t = 2.0 * h / 3.0;
  return smooth_share((rho - (h - t / 2.0)) / t);
}

double base_filter(double rho) { return mesa(rho, kBaseHalf); }

double dom_filter(int band, double rho) {
  const double outer = mesa(rho, std::ldexp(1.0, -(band - 1)));
  const double inner =
      band < kCortexBands ? mesa(rho, std::ldexp(1.0, -band)) : base_filter(rho);
  return std::max(0.0, outer - inner);
}

double fan_center_rad(int orientation) {
  return (orientation - 1) * (kPi / 6.0) - kPi / 2.0;
}

double fan_filter(int orientation, double theta) {
  double d = theta - fan_center_rad(orientation);
  d -= kPi * std::round(d / kPi);  // orientation is periodic in 180 deg
  return smooth_share(std::abs(d) / kFanHalfWidth);
}

double nyquist_symmetry(double fx, double fy) {
  const double edge = std::max(std::abs(fx), std::abs(fy));
  return 1.0 - smooth_share((edge - (0.5 - kNyquistBlend)) / kNyquistBlend);
}

double fan_share(int orientation, double fx, double fy) {
  const double theta = std::atan2(fy, fx);
  const double own = fan_filter(orientation, theta);
  const double b = nyquist_symmetry(fx, fy);
  if (b <= 0) return own;
  return own + 0.5 * b * (fan_filter(orientation, -theta) - own);
}

double band_peak_cycles_per_pixel(int band) {
  if (band >= kBaseBand) return 0.5 * kBaseCutoff;
  return (2.0 / 3.0) * std::ldexp(1.0, -(band - 1));
}

CortexChannel cortex_channel(int c) {
  if (c >= kCortexBands * kCortexOrientations) return {kBaseBand, 0};
  return {c / kCortexOrientations + 1, c % kCortexOrientations + 1};
}

CortexFilterBank::CortexFilterBank(int width, int height)
    : bins_(static_cast<std::size_t>(height) * static_cast<std::size_t>(width / 2 + 1)),
      offsets_(kCortexChannels + 1, 0) {
  // Two passes: count per channel, then fill, so that each channel's entries are
  // contiguous and in bin order without a sort.
  for_each_weight(width, height,
                  [&](int c, std::uint32_t, double) { ++offsets_[c + 1]; });
  for (int c = 0; c < kCortexChannels; ++c) offsets_[c + 1] += offsets_[c];
  entries_.resize(offsets_[kCortexChannels]);
  std::vector<std::size_t> next(offsets_.begin(), offsets_.end() - 1);
  for_each_weight(width, height, [&](int c, std::uint32_t bin, double weight) {
    entries_[next[c]++] = {bin, static_cast<float>(weight)};
  });
}

std::size_t CortexFilterBank::bytes_for(int width, int height) {
  std::size_t n = 0;
  for_each_weight(width, height, [&](int, std::uint32_t, double) { ++n; });
  return n * sizeof(Entry) + (kCortexChannels + 1) * sizeof(std::size_t);
}

void CortexFilterBank::apply(int c, const std::complex<float>* spectrum,
                             std::complex<float>* out) const {
  std::memset(static_cast<void*>(out), 0, bins_ * sizeof(std::complex<float>));
  for (const Entry* e = begin(c); e != end(c); ++e)
    out[e->bin] = spectrum[e->bin] * e->weight;
}

void CortexFilterBank::filter_in_place(int c, std::complex<float>* bins) const {
  std::size_t next = 0;
  for (const Entry* e = begin(c); e != end(c); ++e) {
    for (; next < e->bin; ++next) bins[next] = {0.0f, 0.0f};
    bins[e->bin] *= e->weight;
    next = static_cast<std::size_t>(e->bin) + 1;
  }
  for (; next < bins_; ++next) bins[next] = {0.0f, 0.0f};
}

}  // namespace wt
