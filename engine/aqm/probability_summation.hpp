#pragma once
// The psychometric function of each channel and the probability summation over channels:
// P = 1 - prod_c (1 - P_c) with P_c = 1 - exp(-(|dC| / Te)^3.5), i.e. P = 1 - exp(-S)
// with S = sum_c (|dC| / Te)^3.5. The metric accumulates S, which stays exact where P
// rounds to 1, and reads JNDs from it: 1 JND = 75 %, n JND = 1 - 0.25^n.
#include <cmath>
#include <cstdint>

#include "engine/frame/plane.hpp"

namespace wt {

inline constexpr double kPsychometricSlope = 3.5;

// One channel's term of S, d = |dC| / Te >= 0. No clamp is needed: display values are
// clamped to [0, 1], so R <= 100, a channel's amplitude stays within a few hundred, the
// contrast scale within ~2.2 and the CSF within ~250: d < 1e6 and d^3.5 < 1e21.
inline float psychometric_term(float d) { return d * d * d * std::sqrt(d); }

// P of one channel (for tests and reports; the metric sums terms instead).
double psychometric_probability(double contrast_difference, double threshold_elevation);

// P = 1 - exp(-S).
double probability_from_sum(double s);
// n = log(1 - P) / log(0.25); P = 1 gives +inf.
double jnd(double probability);
// P(n JND) = 1 - 0.25^n.
double probability_of_jnd(double n);

// Share of pixels with P >= threshold among those whose `ignore` byte is 0 (all pixels
// when ignore is null; it must have the map's size). 0 when no pixel counts.
double share_above(const Plane<float>& probability, double threshold,
                   const Plane<std::uint8_t>* ignore = nullptr);

}  // namespace wt
