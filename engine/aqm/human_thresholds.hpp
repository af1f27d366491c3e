#pragma once
// Human detection sensitivities (data/csf-thresholds.csv: ModelFest, Robson 1966,
// Laird 2006), read for checking the model against them with its published constants.
#include <string>
#include <vector>

namespace wt {

struct HumanThreshold {
  std::string dataset;
  double luminance = 0;      // cd/m^2 of the background
  double frequency_cpd = 0;  // s_frequency
  double sigma_deg = 0;      // ge_sigma: the Gabor envelope
  double temporal_hz = 0;    // t_frequency
  double sensitivity = 0;    // 1 / threshold contrast
  // A drifting pattern's temporal frequency is its speed times its spatial frequency.
  double velocity_deg_s() const { return temporal_hz / frequency_cpd; }
};

// Columns found by name in the header. Throws wt::Error naming the file and line.
std::vector<HumanThreshold> read_human_thresholds(const std::string& path);

}  // namespace wt
