#include "engine/aqm/animation_quality_metric.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/aqm/amplitude_nonlinearity.hpp"
#include "engine/aqm/cortex_transform.hpp"
#include "engine/aqm/display_model.hpp"
#include "engine/aqm/fft.hpp"
#include "engine/aqm/global_contrast.hpp"
#include "engine/aqm/mirror_padding.hpp"
#include "engine/aqm/spatio_velocity_csf.hpp"
#include "engine/aqm/threshold_elevation.hpp"
#include "engine/util/error.hpp"
#include "engine/util/parallel.hpp"

namespace wt {
namespace {

// The 31 channels are split between two lanes by channel parity, whatever the number of
// threads: each lane sums its own channels in a fixed order and the two sums are added
// in a fixed order, so 1 and 2 threads give bit-identical maps. With one thread the
// lanes take turns on one set of scratch planes (the sums stay apart).
constexpr int kLanes = 2;

std::string size_text(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

// Runs task(0) and task(1), on two threads of the pool when asked.
template <class Task>
void run_lanes(int threads, Task task) {
  parallel_for(kLanes, std::max(1, threads), task);  // (0 would mean every core)
}

// The scratch of one lane's channels.
struct Lane {
  FftArray<std::complex<float>> bins;
  std::array<FftArray<float>, 2> channel;   // reference, test
  std::array<FftArray<float>, 2> envelope;  // their local amplitude (phase uncertainty)
  std::vector<float> scratch;               // one column pass of the box filter
};

// Phase uncertainty (Daly): an oriented channel's value swings through zero twice per
// period of its carrier even on a strong texture, and a mask read at the zero crossings
// would mask nothing. The mask is the channel's local amplitude instead: the mean of
// |value - offset| over a box about one carrier period wide, times pi/2 (the amplitude of
// a sinusoid whose mean absolute value that is). Separable running sums over the padded
// plane (its mirror margins serve the borders).
// The base band has no carrier: its local mean |value - offset| is its contrast (gain 1).
void local_amplitude(const float* in, float offset, int w, int h, int radius,
                     bool carrier, float* out, std::vector<float>& column) {
  const auto n = static_cast<float>(2 * radius + 1);
  const float gain = (carrier ? std::numbers::pi_v<float> / 2.0f : 1.0f) / (n * n);
  const auto at = [](int i, int size) { return std::clamp(i, 0, size - 1); };
  // Rows: out holds the row sums of |v - offset|.
  for (int y = 0; y < h; ++y) {
    const float* row = in + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    float* dst = out + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    float acc = 0;
    for (int k = -radius; k <= radius; ++k) acc += std::abs(row[at(k, w)] - offset);
    for (int x = 0; x < w; ++x) {
      dst[x] = acc;
      acc += std::abs(row[at(x + radius + 1, w)] - offset) -
             std::abs(row[at(x - radius, w)] - offset);
    }
  }
  // Columns, in place through one column of scratch.
  column.resize(static_cast<std::size_t>(h));
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y)
      column[static_cast<std::size_t>(y)] =
          out[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x];
    float acc = 0;
    for (int k = -radius; k <= radius; ++k)
      acc += column[static_cast<std::size_t>(at(k, h))];
    for (int y = 0; y < h; ++y) {
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x] = acc * gain;
      acc += column[static_cast<std::size_t>(at(y + radius + 1, h))] -
             column[static_cast<std::size_t>(at(y - radius, h))];
    }
  }
}

// The local adaptation pool: a Gaussian of this standard deviation.
constexpr double kAdaptationPool = 0.1;  // degrees

// w[0..r] of a normalised Gaussian of standard deviation sigma pixels, r = ceil(3 sigma).
std::vector<float> gaussian_half_kernel(double sigma) {
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> w(static_cast<std::size_t>(r) + 1);
  double total = 0;
  for (int i = 0; i <= r; ++i) {
    w[static_cast<std::size_t>(i)] = std::exp(-0.5 * i * i / (sigma * sigma));
    total += (i ? 2 : 1) * w[static_cast<std::size_t>(i)];
  }
  std::vector<float> out(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) out[i] = static_cast<float>(w[i] / total);
  return out;
}

// Separable blur of a w x h plane in place through a scratch plane of the same size,
// clamped at its borders (the plane is the mirror-padded frame, whose margins serve the
// image's borders). Both passes run along rows, so that the compiler vectorises them.
void gaussian_blur(float* plane, int w, int h, const std::vector<float>& half,
                   float* scratch) {
  const int r = static_cast<int>(half.size()) - 1;
  const auto row = [w](float* p, int y) { return p + static_cast<std::size_t>(y) * w; };
  // Columns: plane -> scratch, a whole row at a time.
  for (int y = 0; y < h; ++y) {
    float* dst = row(scratch, y);
    const float* centre = row(plane, y);
    for (int x = 0; x < w; ++x) dst[x] = half[0] * centre[x];
    for (int j = 1; j <= r; ++j) {
      const float* up = row(plane, std::max(y - j, 0));
      const float* down = row(plane, std::min(y + j, h - 1));
      const float wj = half[static_cast<std::size_t>(j)];
      for (int x = 0; x < w; ++x) dst[x] += wj * (up[x] + down[x]);
    }
  }
  // Rows: scratch -> plane; the interior without clamping, the ends with it.
  for (int y = 0; y < h; ++y) {
    const float* src = row(scratch, y);
    float* dst = row(plane, y);
    for (int x = 0; x < w; ++x) dst[x] = half[0] * src[x];
    const int lo = std::min(r, w), hi = std::max(lo, w - r);
    for (int j = 1; j <= r; ++j) {
      const float wj = half[static_cast<std::size_t>(j)];
      for (int x = lo; x < hi; ++x) dst[x] += wj * (src[x - j] + src[x + j]);
      for (int x = 0; x < lo; ++x)
        dst[x] += wj * (src[std::max(x - j, 0)] + src[std::min(x + j, w - 1)]);
      for (int x = hi; x < w; ++x)
        dst[x] += wj * (src[std::max(x - j, 0)] + src[std::min(x + j, w - 1)]);
    }
  }
}

// Half the carrier period of a band, in pixels: the box is 2 radius + 1 wide.
int phase_radius(int band) {
  return std::max(1,
                  static_cast<int>(std::lround(0.5 / band_peak_cycles_per_pixel(band))));
}

}  // namespace

struct AnimationQualityMetric::Impl {
  int width, height;
  ViewingConditions viewing;
  int threads;
  int padded_width, padded_height;
  RealFft2d fft;
  CortexFilterBank bank;
  std::array<CsfTable, kBaseBand> csf;  // per band 1..5 and the base
  std::array<ThresholdElevationTable, kBaseBand> elevation;
  std::array<FftArray<std::complex<float>>, 2> spectrum;  // reference, test
  std::vector<Lane> lanes;                                // one per thread
  std::array<std::vector<float>, kLanes> sums;  // S of each lane's channels, per pixel
  // Retinal velocity vectors in deg/s per pixel before projection and drift floor:
  // without tracking (the image velocity itself), and with smooth pursuit, which keeps
  // its direction: untracked times pursuit_gain.
  std::vector<V2f> untracked;
  std::vector<float> pursuit_gain;
  bool scratch_held = false;  // the scratch above, freed by release_scratch()
  std::array<const Plane<V3f>*, 2> images{};  // reference, test of the current compare
  std::vector<float> pool_weights;            // the adaptation pool's half kernel

  Impl(int w, int h, const ViewingConditions& v, int t)
      : width(w),
        height(h),
        viewing(v),
        threads(t),
        padded_width(padded_size(w)),
        padded_height(padded_size(h)),
        fft(padded_width, padded_height),
        bank(padded_width, padded_height) {
    for (int b = 1; b <= kBaseBand; ++b) {
      csf[b - 1] = CsfTable(band_peak_cycles_per_pixel(b) * v.ppd);
      elevation[b - 1] = ThresholdElevationTable(masking_slope(b));
    }
    pool_weights = gaussian_half_kernel(kAdaptationPool * v.ppd);
  }

  void allocate_scratch() {
    if (scratch_held) return;
    for (auto& s : spectrum) s = FftArray<std::complex<float>>(fft.bin_count());
    lanes.resize(static_cast<std::size_t>(threads));
    for (auto& lane : lanes) {
      lane.bins = FftArray<std::complex<float>>(fft.bin_count());
      for (auto& c : lane.channel) c = FftArray<float>(fft.real_count());
      for (auto& e : lane.envelope) e = FftArray<float>(fft.real_count());
    }
    for (auto& sum : sums) sum.assign(pixels(), 0.0f);
    untracked.assign(pixels(), V2f(0, 0));
    pursuit_gain.assign(pixels(), 0.0f);
    scratch_held = true;
  }

  void release_scratch() {
    for (auto& s : spectrum) s = FftArray<std::complex<float>>();
    lanes.clear();
    lanes.shrink_to_fit();
    for (auto& sum : sums) std::vector<float>().swap(sum);
    std::vector<V2f>().swap(untracked);
    std::vector<float>().swap(pursuit_gain);
    scratch_held = false;
  }

  std::size_t pixels() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }

  // value(pixel) into the padded buffer, then its mirror margins. Returns the sum of the
  // values over the image's own pixels.
  template <class Value>
  double fill_padded(const Plane<V3f>& image, float* padded, Value value) const {
    const int pw = padded_width;
    double sum = 0;
    for (int y = 0; y < height; ++y) {
      float* row =
          padded + static_cast<std::size_t>(y + kMirrorMargin) * pw + kMirrorMargin;
      double row_sum = 0;
      for (int x = 0; x < width; ++x) {
        row[x] = value(image(x, y));
        row_sum += row[x];
      }
      sum += row_sum;
    }
    for (int py = 0; py < padded_height; ++py) {
      const int sy = mirror_index(py, height) + kMirrorMargin;
      float* row = padded + static_cast<std::size_t>(py) * pw;
      const float* src = padded + static_cast<std::size_t>(sy) * pw;
      for (int px = 0; px < pw; ++px) {
        const bool inside = py == sy && px >= kMirrorMargin && px < kMirrorMargin + width;
        if (!inside) row[px] = src[mirror_index(px, width) + kMirrorMargin];
      }
    }
    return sum;
  }

  // Display model, luminance and non-linearity into the padded buffer, one forward FFT.
  // Returns the sum of R over the image's own pixels.
  double analyse(const Plane<V3f>& image, float* padded, std::complex<float>* out) const {
    const DisplayModel display = DisplayModel::of(viewing);
    const double sum = fill_padded(image, padded, [&](const V3f& rgb) {
      return amplitude_nonlinearity(display.luminance(rgb));
    });
    fft.forward(padded, out);
    return sum;
  }

  // The base band, from R of the luminance pooled over kAdaptationPool (a Gaussian),
  // not from R of each pixel: R is concave, so under a fine high-contrast grating the
  // mean of R(L) drops (a distortion product ~0.06 c^2 in ln R), and the base band saw
  // that darkening before the grating itself (a 10 cpd Gabor at 0.48 contrast, untracked
  // at 2 deg/s, read 0.30 log10 too visible). The eye adapts to a local mean, not to the
  // compressive non-linearity's DC. The pool is small so that a bright object's
  // luminance does not spill far into a dark surround, where R is steep. In FFTW's
  // unnormalised units, like the other channels.
  void base_channel(Lane& lane, int c, const Plane<V3f>& image, float* out) {
    const DisplayModel display = DisplayModel::of(viewing);
    fill_padded(image, out, [&](const V3f& rgb) { return display.luminance(rgb); });
    // envelope[0] is free until both images' channels are built.
    gaussian_blur(out, padded_width, padded_height, pool_weights,
                  lane.envelope[0].data());
    for (std::size_t i = 0; i < fft.real_count(); ++i)
      out[i] = amplitude_nonlinearity(out[i]);
    fft.forward(out, lane.bins.data());
    bank.filter_in_place(c, lane.bins.data());
    fft.inverse(lane.bins.data(), out);
  }

  void prepare_velocity(const Plane<V2f>* field, V2f uniform) {
    // px/frame -> deg/s.
    const auto scale = static_cast<float>(viewing.fps / viewing.ppd);
    for (std::size_t i = 0; i < pixels(); ++i) {
      const V2f v = (field ? (*field)[i] : uniform) * scale;
      untracked[i] = v;
      const float speed = std::sqrt(v.x * v.x + v.y * v.y);
      // The eye follows the motion's direction; its retinal residue keeps that direction
      // (negative when the eye leads). At rest, only the drift floor remains.
      const auto r = static_cast<float>(pursuit_retinal_speed(speed));
      pursuit_gain[i] = speed > 0 ? r / speed : 0.0f;
    }
  }

  // One channel's contribution to S at every pixel. Per row, in passes: table lookups
  // (scalar) apart from the arithmetic between them (which the compiler vectorises).
  template <Tracking mode, bool oriented>
  void accumulate(const Lane& lane, int band, V2f n, float scale, float offset,
                  float* sum) const {
    const CsfTable& table = csf[band - 1];
    const ThresholdElevationTable& te = elevation[band - 1];
    const auto drift = static_cast<float>(kDriftVelocity);
    // Velocity along the channel's frequency vector: motion along the stripes does not
    // blur them. The base band has no orientation and sees the whole speed.
    auto speed = [&](const V2f& r) {
      const float s =
          oriented ? std::abs(r.x * n.x + r.y * n.y) : std::sqrt(r.x * r.x + r.y * r.y);
      return s > drift ? s : drift;
    };
    constexpr int kChunk = 256;
    float sensitivity[kChunk], masking[kChunk], difference[kChunk], elevation_[kChunk];
    const std::size_t pw = static_cast<std::size_t>(padded_width);
    for (int y = 0; y < height; ++y) {
      const std::size_t start =
          (static_cast<std::size_t>(y) + kMirrorMargin) * pw + kMirrorMargin;
      const std::size_t row =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
      for (int x0 = 0; x0 < width; x0 += kChunk) {
        const int count = std::min(kChunk, width - x0);
        const std::size_t first = row + static_cast<std::size_t>(x0);
        const float* ref = lane.channel[0].data() + start + x0;
        const float* tst = lane.channel[1].data() + start + x0;
        const float* ref_amplitude = lane.envelope[0].data() + start + x0;
        const float* tst_amplitude = lane.envelope[1].data() + start + x0;
        const float* gain = pursuit_gain.data() + first;
        const V2f* still = untracked.data() + first;
        for (int j = 0; j < count; ++j) {
          if constexpr (mode == Tracking::Pursuit) {
            sensitivity[j] = table(speed(still[j] * gain[j]));
          } else if constexpr (mode == Tracking::None) {
            sensitivity[j] = table(speed(still[j]));
          } else {
            sensitivity[j] =
                std::max(table(speed(still[j] * gain[j])), table(speed(still[j])));
          }
        }
        for (int j = 0; j < count; ++j) {
          const float k = scale * sensitivity[j];
          const float cm = k * (ref[j] - offset), ct = k * (tst[j] - offset);
          // Te is monotone in |m|, so the smaller elevation of the two images (mutual
          // masking) is the elevation of the smaller mask: one lookup, not two. The table
          // never reads below 1, which is the other half of mutual masking. The masks are
          // the channels' local amplitudes (phase uncertainty).
          masking[j] = k * std::min(tst_amplitude[j], ref_amplitude[j]);
          difference[j] = std::abs(ct - cm);
        }
        for (int j = 0; j < count; ++j) elevation_[j] = te(masking[j]);
        float* out = sum + first;
        for (int j = 0; j < count; ++j)
          out[j] += psychometric_term(difference[j] / elevation_[j]);
      }
    }
  }

  void process_channel(Lane& lane, int c, const GlobalContrast& contrast, float* sum) {
    const CortexChannel ch = cortex_channel(c);
    const bool oriented = ch.orientation > 0;
    for (int image = 0; image < 2; ++image) {
      if (!oriented) {
        base_channel(lane, c, *images[image], lane.channel[image].data());
        continue;
      }
      bank.apply(c, spectrum[image].data(), lane.bins.data());
      fft.inverse(lane.bins.data(), lane.channel[image].data());
    }
    const double theta = oriented ? fan_center_rad(ch.orientation) : 0.0;
    const V2f n(static_cast<float>(std::cos(theta)), static_cast<float>(std::sin(theta)));
    // FFTW's inverse is unnormalised: channel values are R x (padded pixel count).
    const double count = static_cast<double>(fft.real_count());
    const auto scale = static_cast<float>(contrast.scale / count);
    // The base band holds the mean itself: its contrast is the departure from the common
    // mean, or every pixel would carry contrast 1 and mask itself.
    const auto offset =
        static_cast<float>(oriented ? 0.0 : contrast.mean_response * count);
    for (int image = 0; image < 2; ++image)
      local_amplitude(lane.channel[image].data(), offset, padded_width, padded_height,
                      phase_radius(ch.band), oriented, lane.envelope[image].data(),
                      lane.scratch);
    switch (viewing.tracking) {
      case Tracking::Pursuit:
        oriented
            ? accumulate<Tracking::Pursuit, true>(lane, ch.band, n, scale, offset, sum)
            : accumulate<Tracking::Pursuit, false>(lane, ch.band, n, scale, offset, sum);
        break;
      case Tracking::None:
        oriented
            ? accumulate<Tracking::None, true>(lane, ch.band, n, scale, offset, sum)
            : accumulate<Tracking::None, false>(lane, ch.band, n, scale, offset, sum);
        break;
      case Tracking::Conservative:
        oriented ? accumulate<Tracking::Conservative, true>(lane, ch.band, n, scale,
                                                            offset, sum)
                 : accumulate<Tracking::Conservative, false>(lane, ch.band, n, scale,
                                                             offset, sum);
        break;
    }
  }

  void check_inputs(const Plane<V3f>& reference, const Plane<V3f>& test,
                    const Plane<V2f>* velocity) const {
    auto check_size = [&](int w, int h, const char* what) {
      if (w != width || h != height)
        throw Error(std::string("aqm: the ") + what + " is " + size_text(w, h) +
                    " but the metric was made for " + size_text(width, height));
    };
    check_size(reference.width(), reference.height(), "reference frame");
    check_size(test.width(), test.height(), "test frame");
    if (velocity) check_size(velocity->width(), velocity->height(), "velocity field");
    require_finite(reference, "the reference frame");
    require_finite(test, "the test frame");
    if (velocity) require_finite(*velocity, "the velocity field");
  }

  AqmResult compare(const Plane<V3f>& reference, const Plane<V3f>& test,
                    const Plane<V2f>* field, V2f uniform) {
    check_inputs(reference, test, field);
    if (!field && !(std::isfinite(uniform.x) && std::isfinite(uniform.y)))
      throw Error("aqm: the velocity is not finite; NaN and Inf are refused");
    allocate_scratch();
    AqmResult result;
    result.probability = Plane<float>(width, height);
    result.jnd = Plane<float>(width, height);

    std::array<double, 2> response_sum{};
    images = {&reference, &test};
    // Lane l's scratch (one thread: both lanes take turns on one).
    const auto scratch = [&](int l) -> Lane& {
      return lanes[static_cast<std::size_t>(l) % lanes.size()];
    };
    run_lanes(threads, [&](int i) {
      response_sum[i] =
          analyse(*images[i], scratch(i).channel[0].data(), spectrum[i].data());
      if (i == 0) prepare_velocity(field, uniform);
    });

    const GlobalContrast contrast =
        global_contrast(response_sum[0], response_sum[1], pixels());
    run_lanes(threads, [&](int l) {
      std::vector<float>& sum = sums[static_cast<std::size_t>(l)];
      std::fill(sum.begin(), sum.end(), 0.0f);
      for (int c = l; c < kCortexChannels; c += kLanes)
        process_channel(scratch(l), c, contrast, sum.data());
    });

    const float per_jnd = static_cast<float>(1.0 / std::log(4.0));
    double total = 0, highest = 0;
    std::size_t above_1 = 0, above_2 = 0;
    for (std::size_t i = 0; i < pixels(); ++i) {
      const float s = sums[0][i] + sums[1][i];
      const float p = -std::expm1(-s);
      result.probability[i] = p;
      result.jnd[i] = s * per_jnd;
      total += p;
      highest = std::max(highest, static_cast<double>(p));
      above_1 += p >= 0.75f;
      above_2 += p >= 0.9375f;
    }
    const auto n = static_cast<double>(pixels());
    result.max_probability = highest;
    result.mean_probability = total / n;
    result.share_above_1jnd = static_cast<double>(above_1) / n;
    result.share_above_2jnd = static_cast<double>(above_2) / n;
    return result;
  }

  std::size_t table_bytes() const {
    std::size_t b = 0;
    for (const auto& t : csf) b += t.bytes();
    for (const auto& t : elevation) b += t.bytes();
    return b;
  }
};

AnimationQualityMetric::AnimationQualityMetric(int width, int height,
                                               const ViewingConditions& viewing,
                                               int threads) {
  if (width < 1 || height < 1)
    throw Error("aqm: frame size " + size_text(width, height) + " is empty");
  if (threads < 1 || threads > 2)
    throw Error("aqm: threads must be 1 or 2, got " + std::to_string(threads));
  validate(viewing);
  impl_ = std::make_unique<Impl>(width, height, viewing, threads);
}

AnimationQualityMetric::~AnimationQualityMetric() = default;

AqmResult AnimationQualityMetric::compare(const Plane<V3f>& reference,
                                          const Plane<V3f>& test,
                                          const Plane<V2f>& velocity) {
  return impl_->compare(reference, test, &velocity, V2f(0, 0));
}

AqmResult AnimationQualityMetric::compare(const Plane<V3f>& reference,
                                          const Plane<V3f>& test, V2f velocity) {
  return impl_->compare(reference, test, nullptr, velocity);
}

int AnimationQualityMetric::width() const { return impl_->width; }
int AnimationQualityMetric::height() const { return impl_->height; }
const ViewingConditions& AnimationQualityMetric::viewing() const {
  return impl_->viewing;
}

namespace {

// What release_scratch() frees: the spectra, each thread's scratch, the lanes' sums and
// the retinal velocities.
std::size_t scratch(int width, int height, int threads) {
  const std::size_t pw = static_cast<std::size_t>(padded_size(width));
  const std::size_t ph = static_cast<std::size_t>(padded_size(height));
  const std::size_t pixels =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t bins = ph * (pw / 2 + 1) * sizeof(std::complex<float>);
  const std::size_t reals = pw * ph * sizeof(float);
  const std::size_t spectra = 2 * bins;
  const std::size_t lanes =
      static_cast<std::size_t>(threads) * (bins + 4 * reals + ph * sizeof(float)) +
      kLanes * pixels * sizeof(float);  // the scratch a thread, the sums
  const std::size_t velocity = pixels * (sizeof(V2f) + sizeof(float));
  return spectra + lanes + velocity;
}

}  // namespace

std::size_t AnimationQualityMetric::working_set_bytes(int width, int height,
                                                      int threads) {
  if (width < 1 || height < 1) return 0;
  threads = std::clamp(threads, 1, 2);
  const std::size_t result = 2 * static_cast<std::size_t>(width) *
                             static_cast<std::size_t>(height) * sizeof(float);
  return scratch(width, height, threads) + resident_bytes(width, height) + result;
}

std::size_t AnimationQualityMetric::resident_bytes(int width, int height) {
  if (width < 1 || height < 1) return 0;
  return CortexFilterBank::bytes_for(padded_size(width), padded_size(height)) +
         kBaseBand * (CsfTable(1.0).bytes() + ThresholdElevationTable(1.0).bytes());
}

std::size_t AnimationQualityMetric::scratch_bytes(int width, int height, int threads) {
  if (width < 1 || height < 1) return 0;
  return scratch(width, height, std::clamp(threads, 1, 2));
}

void AnimationQualityMetric::release_scratch() { impl_->release_scratch(); }

std::size_t AnimationQualityMetric::allocated_bytes() const {
  const Impl& m = *impl_;
  std::size_t b = m.bank.bytes() + m.table_bytes();
  for (const auto& s : m.spectrum) b += s.bytes();
  for (const auto& sum : m.sums) b += sum.size() * sizeof(float);
  for (const auto& lane : m.lanes) {
    b += lane.bins.bytes();
    for (const auto& c : lane.channel) b += c.bytes();
    for (const auto& e : lane.envelope) b += e.bytes();
    b += static_cast<std::size_t>(m.padded_height) * sizeof(float);  // the scratch column
  }
  b += m.untracked.size() * sizeof(V2f) + m.pursuit_gain.size() * sizeof(float);
  return b + 2 * m.pixels() * sizeof(float);  // the result's two planes
}

}  // namespace wt
