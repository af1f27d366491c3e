#pragma once
// The angle between two vectors from the length of their cross product and their dot
// product: atan2(s, c) for s >= 0, in [0, pi]. A polynomial instead of the C library's
// atan2, which was a tenth of a frame's time in the direct light's closed forms (Lambert's
// formula takes one per emitter edge per shading point). Relative error below 1e-13
// (tests/util/vector_angle_test.cpp measures it against std::atan2).
#include <cmath>
#include <numbers>

namespace wt {

inline double vector_angle(double s, double c) {
  constexpr double kPi = std::numbers::pi;
  // tan(pi / 8): above it the argument is moved down by pi / 4.
  constexpr double kTanEighth = 0.41421356237309503;
  const double ac = std::abs(c);
  const bool steep = s > ac;  // past pi / 4: the complement's tangent
  const double num = steep ? ac : s, den = steep ? s : ac;
  if (den == 0.0) return std::signbit(c) ? kPi : 0.0;  // both zero, as atan2(0, +-0)
  double t = num / den;                      // in [0, 1]; NaN passes through
  double base = 0;
  if (t > kTanEighth) {
    t = (t - 1.0) / (t + 1.0);  // atan(t) = pi / 4 + atan((t - 1) / (t + 1))
    base = 0.25 * kPi;
  }
  // atan(t) = t P(t^2) on |t| <= tan(pi / 8): a Chebyshev interpolant of degree 8 in t^2
  // (relative error 3e-14).
  const double u = t * t;
  double p = 0.030663121261200313;
  p = p * u - 0.058745544475128454;
  p = p * u + 0.07563717761887503;
  p = p * u - 0.09078394218243556;
  p = p * u + 0.11110385224289518;
  p = p * u - 0.14285690431767997;
  p = p * u + 0.1999999960505869;
  p = p * u - 0.3333333333080448;
  p = p * u + 0.9999999999999732;
  double a = base + t * p;
  if (steep) a = 0.5 * kPi - a;
  return c < 0 ? kPi - a : a;
}

}  // namespace wt
