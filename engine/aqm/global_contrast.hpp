#pragma once
// Contrast units of the channels. The paper (section 5.2, after Eriksson et al.) divides
// a channel of the non-linear image by the mean response of the whole image. That makes
// the sensitivity independent of how bright the frame is: a mostly black frame divides
// by a near-zero mean, and its faint differences come out as huge contrasts. Here the
// channels are divided by the response at one fixed adapting luminance, the level at
// which the CSF was calibrated: the amplitude non-linearity R(L) then carries the loss
// of sensitivity in the dark (for L << 100 cd/m^2 a Weber contrast gives a response
// change ~ L^0.37), and a frame at the calibration level reads as before.
#include <cstddef>

namespace wt {

// The one calibration of the metric (see README.md): contrast is first divided by the
// non-linearity's log-slope at the adapting level, so that it reads as luminance contrast
// again, then multiplied by this gain. The gain was fixed once, on one stimulus (a static
// 5 cpd Gabor, sigma 1 deg, at 30 ppd on a 50 cd/m^2 background), so that the Michelson
// contrast 1 / CSF(5 cpd, 0.15 deg/s) is detected with probability 0.75 (1 JND).
// Measured: 1.1056 (stored rounded). (ln 4)^(1/3.5) = 1.0978 would be the gain if the
// stimulus fell into one channel with filter gain 1; the rest is the Gabor's spectral
// spread.
inline constexpr double kCalibrationGain = 1.106;

// The adapting luminance the contrast is measured against: the calibration stimulus'
// background (global_contrast.cpp's gain was measured there).
inline constexpr double kAdaptingLuminance = 50;  // cd/m^2

struct GlobalContrast {
  double mean_response;  // mean R over both images: the base band's zero of contrast
  double log_slope;      // d ln R / d ln L at R(kAdaptingLuminance)
  double scale;  // channel value -> calibrated contrast: gain / (R(L_a) x slope)
};

GlobalContrast global_contrast(double response_sum_reference, double response_sum_test,
                               std::size_t pixels);

}  // namespace wt
