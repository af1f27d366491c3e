#pragma once
// The metric's detection threshold for a drifting Gabor, measured the way an observer's
// is: the contrast at which the peak probability reaches 0.75 (1 JND), against a uniform
// field. Used to calibrate the metric once and to check it against 1/CSF and human data.
#include "engine/aqm/viewing_conditions.hpp"
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

namespace wt {

struct GaborStimulus {
  double frequency_cpd = 5;
  double sigma_deg = 1;        // standard deviation of the Gaussian envelope
  double velocity_deg_s = 0;   // drift along the frequency vector (across the stripes)
  double orientation_deg = 0;  // direction of the frequency vector; 0 = along x
  double background = 0.5;     // display value of the field (x peak = cd/m^2)
};

// Square image side covering +-3 sigma (even, at least 16 pixels).
int gabor_image_size(const GaborStimulus& s, double ppd);
// Display values background x (1 + contrast x cos(2 pi f x') x envelope), grey.
Plane<V3f> gabor_image(const GaborStimulus& s, double contrast, double ppd, int size);
Plane<V3f> uniform_image(double value, int size);

struct ThresholdMeasurement {
  double contrast = 0;     // Michelson contrast of the carrier at the threshold
  double probability = 0;  // peak P reached there
  int evaluations = 0;
  bool detectable = false;  // false when even contrast 1 stays below the target
};

// Searches the contrast (secant on log P-summation vs log contrast, starting at 1 / CSF)
// until the peak probability is within 1e-4 of `target`.
ThresholdMeasurement detection_threshold(const GaborStimulus& s,
                                         const ViewingConditions& viewing,
                                         double target = 0.75, int threads = 2);

}  // namespace wt
