#pragma once
// Kelly's spatio-velocity contrast sensitivity function with Daly's coefficients for CRT
// luminance levels (~100 cd/m^2), and the retinal velocity it is read at (paper, eq.
// 4-5).
#include <algorithm>
#include <cmath>

#include "engine/aqm/octave_table.hpp"
#include "engine/aqm/viewing_conditions.hpp"

namespace wt {

inline constexpr double kCsfC0 = 1.14;
inline constexpr double kCsfC1 = 0.67;
inline constexpr double kCsfC2 = 1.7;
// Natural drift of a fixating eye: the retinal image never stands still.
inline constexpr double kDriftVelocity = 0.15;  // deg/s
inline constexpr double kPursuitEfficiency = 0.82;
inline constexpr double kPursuitMaxVelocity = 80.0;  // deg/s

// rho in cycles per degree, r retinal velocity in deg/s. The formula is undefined at
// r = 0 (log and the factor r), so r must be > 0; the pipeline floors it at the drift.
// Returns 0 for r <= 0 or rho <= 0 rather than NaN.
double spatio_velocity_csf(double rho_cpd, double r_deg_s);

// Frequency of peak sensitivity at retinal velocity r.
double csf_peak_frequency(double r_deg_s);

// Signed retinal speed along the motion when smooth pursuit tracks an image speed v:
// the eye follows at min(0.82 v + 0.15, 80); negative when the eye leads (slow motion).
double pursuit_retinal_speed(double v_deg_s);

// The eye's drift keeps the retinal speed from reaching 0.
inline double drift_floor(double r_deg_s) {
  return std::max(std::abs(r_deg_s), kDriftVelocity);
}

// Sensitivity to a pattern of frequency rho moving at v deg/s across its stripes, read at
// the retinal velocity the tracking mode implies (Conservative: the larger of the two).
double csf_for_image_velocity(double rho_cpd, double v_deg_s, Tracking tracking);

// CSF(rho, r) for one band's frequency, tabulated over r in [drift, 4096 deg/s] for the
// per-pixel loop (the closed form costs a log, a pow and an exp per channel and pixel).
// 256 samples per octave: relative error below 1e-4 wherever the sensitivity exceeds 1
// (threshold contrast <= 1, all that a display can show), below 3e-4 down to 1e-3.
class CsfTable {
 public:
  CsfTable() = default;
  explicit CsfTable(double rho_cpd);
  double frequency() const { return rho_; }
  // r must already be floored at the drift velocity; larger r than the table's end read
  // the end (sensitivity there is 0 to float precision for every band).
  float operator()(float r_deg_s) const { return table_(r_deg_s); }
  std::size_t bytes() const { return table_.bytes(); }

 private:
  double rho_ = 0;
  OctaveTable table_;
};

}  // namespace wt
