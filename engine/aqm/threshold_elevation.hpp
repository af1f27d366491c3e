#pragma once
// Daly's threshold elevation: how much a channel's own content (the mask) raises the
// contrast needed to see a change in it. Applied to CSF-normalised contrast.
#include "engine/aqm/octave_table.hpp"

namespace wt {

inline constexpr double kMaskingB = 4.0;
// From Daly's W = 6 and Q = 0.7.
inline constexpr double kMaskingK1 = 0.015287;
inline constexpr double kMaskingK2 = 392.498;

// Te(m) = (1 + (k1 (k2 |m|)^s)^b)^(1/b).
double threshold_elevation(double m, double slope);

// Slope s of the masking function: 1.0 for bands 1-3, 0.8 for bands 4-5, 0.7 for the
// base band (band 6 here). Low frequencies mask less steeply.
double masking_slope(int band);

// Te tabulated over |m| at 128 samples per octave, relative error < 1e-4 (the per-pixel
// loop would otherwise pay a pow per channel, pixel and image). Below 1e-6 Te is 1 to
// float precision; the table ends at 1e7, far beyond any displayable contrast times the
// largest sensitivity. Monotone, and never below 1 (Te >= 1, and interpolating between
// floats >= 1 cannot round below 1).
class ThresholdElevationTable {
 public:
  ThresholdElevationTable() = default;
  explicit ThresholdElevationTable(double slope);
  float operator()(float abs_m) const { return table_(abs_m); }
  std::size_t bytes() const { return table_.bytes(); }

 private:
  OctaveTable table_;
};

// Mutual masking (both images mask): the smaller elevation, never below 1. Symmetric in
// its arguments, so the metric is too.
inline float mutual_threshold_elevation(float te_test, float te_reference) {
  const float te = te_test < te_reference ? te_test : te_reference;
  return te > 1.0f ? te : 1.0f;
}

}  // namespace wt
