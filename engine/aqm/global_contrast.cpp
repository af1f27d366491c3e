#include "engine/aqm/global_contrast.hpp"

#include "engine/aqm/amplitude_nonlinearity.hpp"

namespace wt {

GlobalContrast global_contrast(double sum_reference, double sum_test,
                               std::size_t pixels) {
  GlobalContrast g{};
  g.mean_response = (sum_reference + sum_test) / (2.0 * static_cast<double>(pixels));
  const double adapted = amplitude_nonlinearity(static_cast<float>(kAdaptingLuminance));
  g.log_slope = nonlinearity_log_slope(adapted);
  g.scale = kCalibrationGain / (adapted * g.log_slope);
  return g;
}

}  // namespace wt
