#include "engine/aqm/cortex_transform.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

namespace wt {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFanHalfWidth = kPi / 6.0;  // 30 deg

// The radial weight of each band (index 0..4 = dom 1..5, 5 = base) and the fan weight of
// each orientation at one frequency. Shared by building and by sizing the bank.
struct BinWeights {
  std::array<double, kCortexBands + 1> radial;
  std::array<double, kCortexOrientations> fan;
};

BinWeights bin_weights(double fx, double fy) {
  BinWeights w{};
  const double rho = std::hypot(fx, fy);
  for (int k = 1; k <= kCortexBands; ++k) w.radial[k - 1] = dom_filter(k, rho);
  w.radial[kCortexBands] = base_filter(rho);
  const double theta = std::atan2(fy, fx);
  for (int l = 1; l <= kCortexOrientations; ++l) w.fan[l - 1] = fan_filter(l, theta);
  return w;
}

double frequency(int i, int n) {
  return (2 * i <= n ? i : i - n) / static_cast<double>(n);
}

// Calls emit(channel, bin, weight) for every non-zero filter weight, bins in order.
template <class Emit>
void for_each_weight(int width, int height, Emit emit) {
  const int half = width / 2 + 1;
  for (int y = 0; y < height; ++y) {
    const double fy = frequency(y, height);
    for (int x = 0; x < half; ++x) {
      const auto bin = static_cast<std::uint32_t>(y * half + x);
      const BinWeights w = bin_weights(x / static_cast<double>(width), fy);
      for (int k = 0; k < kCortexBands; ++k) {
        if (w.radial[k] <= 0) continue;
        for (int l = 0; l < kCortexOrientations; ++l)
          if (w.fan[l] > 0)
            emit(k * kCortexOrientations + l, bin, w.radial[k] * w.fan[l]);
      }
      if (w.radial[kCortexBands] > 0)
        emit(kCortexChannels - 1, bin, w.radial[kCortexBands]);
    }
  }
}

}  // namespace

double mesa(double rho, double h) {
  const double t = 2.0 * h / 3.0;
  if (rho <= h - t / 2.0) return 1.0;
  if (rho >= h + t / 2.0) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * (rho - h + t / 2.0) / t));
}

double base_filter(double rho) {
  if (rho >= kBaseCutoff) return 0.0;
  return std::exp(-rho * rho / (2.0 * kBaseSigma * kBaseSigma));
}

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
  d = std::abs(d);
  if (d >= kFanHalfWidth) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * d / kFanHalfWidth));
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

}  // namespace wt
