#include "engine/aqm/global_contrast.hpp"

#include <algorithm>

#include "engine/aqm/amplitude_nonlinearity.hpp"

namespace wt {

GlobalContrast global_contrast(double sum_reference, double sum_test,
                               std::size_t pixels) {
  GlobalContrast g{};
  const double floor = amplitude_nonlinearity(static_cast<float>(kBlackLevel));
  g.mean_response =
      std::max(floor, (sum_reference + sum_test) / (2.0 * static_cast<double>(pixels)));
  g.log_slope = nonlinearity_log_slope(g.mean_response);
  g.scale = kCalibrationGain / (g.mean_response * g.log_slope);
  return g;
}

}  // namespace wt
