#pragma once
// Daly's Cortex transform: 5 radial "dom" bands x 6 fan orientations + a base band, as
// filters on the half spectrum of one real FFT. Frequencies in cycles per pixel.
#include <complex>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wt {

inline constexpr int kCortexBands = 5;
inline constexpr int kCortexOrientations = 6;
inline constexpr int kCortexChannels = kCortexBands * kCortexOrientations + 1;
inline constexpr int kBaseBand = kCortexBands + 1;  // the base band is numbered 6
inline constexpr double kBaseCutoff = 1.0 / 32.0 + 1.0 / 96.0;  // 0.041667 c/p
inline constexpr double kBaseSigma = 0.013889;

// 1 below h - t/2, raised-cosine roll-off to 0 at h + t/2, t = 2h/3.
double mesa(double rho, double h);
double base_filter(double rho);
// k = 1..5: mesa(2^-(k-1)) - mesa(2^-k); band 5 ends at the base. Never negative.
double dom_filter(int band, double rho);
// l = 1..6 around theta_c = (l - 1) 30deg - 90deg, half width 30deg; the angle difference
// is wrapped modulo 180deg since a frequency and its negative are the same orientation.
double fan_filter(int orientation, double theta_rad);
double fan_center_rad(int orientation);

// Where dom_k is 1: (2/3) 2^-(k-1) c/p. For the base band, half its cutoff.
double band_peak_cycles_per_pixel(int band);

// Channel c in [0, 31): c < 30 is band c / 6 + 1, orientation c % 6 + 1; c = 30 is the
// base.
struct CortexChannel {
  int band;         // 1..5, or kBaseBand
  int orientation;  // 1..6; 0 for the base
};
CortexChannel cortex_channel(int c);

// The filters of all 31 channels for a width x height real FFT (FFTW's r2c layout: height
// rows of width / 2 + 1 bins), kept sparse: each bin lies in at most two bands and two
// orientations, so most of the 31 x bins products are 0.
class CortexFilterBank {
 public:
  struct Entry {
    std::uint32_t bin;
    float weight;
  };
  CortexFilterBank(int width, int height);

  // Entries of channel c in increasing bin order.
  const Entry* begin(int c) const { return entries_.data() + offsets_[c]; }
  const Entry* end(int c) const { return entries_.data() + offsets_[c + 1]; }
  // out = spectrum x filter of channel c (out has bin_count() bins; zeroed here).
  void apply(int c, const std::complex<float>* spectrum, std::complex<float>* out) const;

  std::size_t bin_count() const { return bins_; }
  std::size_t bytes() const {
    return entries_.size() * sizeof(Entry) + offsets_.size() * sizeof(std::size_t);
  }
  // What a bank for this FFT size allocates, without building it.
  static std::size_t bytes_for(int width, int height);

 private:
  std::size_t bins_;
  std::vector<Entry> entries_;
  std::vector<std::size_t> offsets_;
};

}  // namespace wt
