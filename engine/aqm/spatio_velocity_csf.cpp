#include "engine/aqm/spatio_velocity_csf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wt {

double spatio_velocity_csf(double rho, double r) {
  if (!(r > 0) || !(rho > 0)) return 0.0;
  const double pi = std::numbers::pi;
  const double k = kCsfC2 * r;
  const double log_term = std::abs(std::log10(k / 3.0));
  const double w = 2.0 * pi * kCsfC1 * rho;
  return kCsfC0 * (6.1 + 7.3 * log_term * log_term * log_term) * k * w * w *
         std::exp(-4.0 * pi * kCsfC1 * rho * (k + 2.0) / 45.9);
}

double csf_peak_frequency(double r) {
  return 45.9 / (2.0 * std::numbers::pi * kCsfC1 * (kCsfC2 * r + 2.0));
}

double pursuit_retinal_speed(double v) {
  return v - std::min(kPursuitEfficiency * v + kDriftVelocity, kPursuitMaxVelocity);
}

double csf_for_image_velocity(double rho, double v, Tracking tracking) {
  const double pursued =
      spatio_velocity_csf(rho, drift_floor(pursuit_retinal_speed(std::abs(v))));
  const double untracked = spatio_velocity_csf(rho, drift_floor(v));
  switch (tracking) {
    case Tracking::Pursuit: return pursued;
    case Tracking::None: return untracked;
    case Tracking::Conservative: return std::max(pursued, untracked);
  }
  return pursued;
}

CsfTable::CsfTable(double rho_cpd)
    : rho_(rho_cpd),
      table_(static_cast<float>(kDriftVelocity), 4096.0f, 8,
             [rho_cpd](double r) { return spatio_velocity_csf(rho_cpd, r); }) {}

}  // namespace wt
