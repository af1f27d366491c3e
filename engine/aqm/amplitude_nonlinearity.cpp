#include "engine/aqm/amplitude_nonlinearity.hpp"

#include <cmath>

namespace wt {

float amplitude_nonlinearity(float l) {
  if (!(l > 0.0f)) return 0.0f;
  return static_cast<float>(kNonlinearityScale) * l / (l + 12.6f * std::pow(l, 0.63f));
}

double nonlinearity_log_slope(double response) {
  return 0.37 * (1.0 - response / kNonlinearityScale);
}

}  // namespace wt
