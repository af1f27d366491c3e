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
inline constexpr double kBaseHalf = 1.0 / 32.0;  // the base is mesa(rho; 1/32)
inline constexpr double kBaseCutoff = kBaseHalf + kBaseHalf / 3.0;  // 0.041667 c/p
// Over the last kNyquistBlend c/p before the spectrum's edge the oriented shares are made
// symmetric in theta -> -theta (see fan_share).
inline constexpr double kNyquistBlend = 0.05;

// Every filter below is a *share*: the shares of all channels add up to 1 at every
// frequency. Transitions are a smooth step flat to the 7th order at both ends,
// I_(1-t)(7, 7) for t in [0, 1] (1 before, 0 after), so that no filter has a kink or a
// jump that would ring across the frame.
double smooth_share(double t);
// A channel's filter is its share to the power 1 / 3.5 (the psychometric slope), so that
// the 3.5-th powers of the channels add up to 1: a grating that falls between two bands
// or two orientations is as detectable after probability summation as one at a channel's
// centre (with plain shares, a 0.5 / 0.5 split loses 2^(1/3.5 - 1) = 0.21 log10).
double channel_weight(double share);

// 1 below h - t/2, smooth step to 0 at h + t/2, t = 2h/3.
double mesa(double rho, double h);
// mesa(rho; 1/32): 1 up to 0.0208 c/p, 0 from kBaseCutoff.
double base_filter(double rho);
// k = 1..5: mesa(2^-(k-1)) - mesa(2^-k); band 5 ends at the base. Never negative.
double dom_filter(int band, double rho);
// l = 1..6 around theta_c = (l - 1) 30deg - 90deg, half width 30deg; the angle difference
// is wrapped modulo 180deg since a frequency and its negative are the same orientation.
double fan_filter(int orientation, double theta_rad);
double fan_center_rad(int orientation);
// 0 inside, rising smoothly to 1 at the spectrum's edge (|fx| or |fy| = 0.5 c/p).
double nyquist_symmetry(double fx, double fy);
// fan_filter at the angle of (fx, fy), blended by nyquist_symmetry towards the mean of
// theta and -theta. The FFT's spectrum is periodic: (0.5, fy) is the same bin as
// (-0.5, fy), i.e. as (0.5, -fy), whose oblique orientation is the mirror one; unblended,
// the oblique filters jump there, and an edge's Nyquist content rings across the whole
// frame as full-width and full-height streaks.
double fan_share(int orientation, double fx, double fy);

// Where dom_k is 1: (2/3) 2^-(k-1) c/p. For the base band, half its cutoff.
double band_peak_cycles_per_pixel(int band);

// Channel c in [0, 31): c < 30 is band c / 6 + 1, orientation c % 6 + 1; c = 30 is the
// base.
struct CortexChannel {
  int band;         // 1..5, or kBaseBand
  int orientation;  // 1..6; 0 for the base
};
CortexChannel cortex_channel(int c);

// The filters (channel weights) of all 31 channels for a width x height real FFT (FFTW's r2c layout: height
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
  // bins = bins x filter of channel c, in place.
  void filter_in_place(int c, std::complex<float>* bins) const;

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
