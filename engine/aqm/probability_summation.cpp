#include "engine/aqm/probability_summation.hpp"

#include <cmath>

#include <string>

#include "engine/util/error.hpp"

namespace wt {

double psychometric_probability(double dc, double te) {
  return -std::expm1(-std::pow(std::abs(dc) / te, kPsychometricSlope));
}

double probability_from_sum(double s) { return -std::expm1(-s); }

double jnd(double p) { return std::log1p(-p) / std::log(0.25); }

double probability_of_jnd(double n) { return 1.0 - std::pow(0.25, n); }

double share_above(const Plane<float>& probability, double threshold,
                   const Plane<std::uint8_t>* ignore) {
  if (ignore && (ignore->width() != probability.width() ||
                 ignore->height() != probability.height()))
    throw Error("aqm: the ignore mask is " + std::to_string(ignore->width()) + "x" +
                std::to_string(ignore->height()) + " but the probability map is " +
                std::to_string(probability.width()) + "x" +
                std::to_string(probability.height()));
  std::size_t counted = 0, above = 0;
  for (std::size_t i = 0; i < probability.size(); ++i) {
    if (ignore && (*ignore)[i]) continue;
    ++counted;
    if (probability[i] >= threshold) ++above;
  }
  return counted ? static_cast<double>(above) / static_cast<double>(counted) : 0.0;
}

}  // namespace wt
