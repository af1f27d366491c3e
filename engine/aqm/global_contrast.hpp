#pragma once
// Global contrast (Eriksson et al.; the paper, section 5.2): a channel of the non-linear
// image divided by the mean response of the whole image, here of both images together so
// that swapping reference and test changes nothing.
#include <cstddef>

namespace wt {

// The one calibration of the metric (see README.md): contrast is first divided by the
// non-linearity's log-slope at the adapting level, so that it reads as luminance contrast
// again, then multiplied by this gain. The gain was fixed once, on one stimulus (a static
// 5 cpd Gabor, sigma 1 deg, at 30 ppd on a 50 cd/m^2 background), so that the Michelson
// contrast 1 / CSF(5 cpd, 0.15 deg/s) is detected with probability 0.75 (1 JND).
// Measured: 1.1146 (stored rounded). (ln 4)^(1/3.5) = 1.0978 would be the gain if the
// stimulus fell into one channel with filter gain 1; the rest is the Gabor's spectral
// spread.
inline constexpr double kCalibrationGain = 1.115;

// A display never emits less than about 0.01 cd/m^2; the mean response is kept at least
// at that level's so that a black pair does not divide by 0.
inline constexpr double kBlackLevel = 0.01;  // cd/m^2

struct GlobalContrast {
  double mean_response;  // mean R over both images, floored at R(kBlackLevel)
  double log_slope;      // d ln R / d ln L at mean_response
  double scale;          // channel value -> calibrated contrast: gain / (mean x slope)
};

GlobalContrast global_contrast(double response_sum_reference, double response_sum_test,
                               std::size_t pixels);

}  // namespace wt
