#include "engine/aqm/threshold_elevation.hpp"

#include <cmath>

namespace wt {

double threshold_elevation(double m, double slope) {
  const double x = kMaskingK1 * std::pow(kMaskingK2 * std::abs(m), slope);
  return std::pow(1.0 + std::pow(x, kMaskingB), 1.0 / kMaskingB);
}

double masking_slope(int band) {
  if (band <= 3) return 1.0;
  if (band <= 5) return 0.8;
  return 0.7;
}

ThresholdElevationTable::ThresholdElevationTable(double slope)
    : table_(1e-6f, 1e7f, 7,
             [slope](double m) { return threshold_elevation(m, slope); }) {}

}  // namespace wt
