#pragma once
// McMillan's warp equation in the relative form (PLAN.md, "Warping"): a source pixel
// x1 = (u1, v1, 1) with generalised disparity delta = 1 / z1 maps to
//   q = H x1 + delta e,   H = K2 R2 R1^T K1^-1,   e = K2 R2 (C1 - C2),
//   u2 = q.x / q.z,  v2 = q.y / q.z,  q.z = z2 / z1.
// Only the difference of the eyes enters, so it stays exact far from the origin (world
// coordinates in float err by pixels at 10 km). Background (z1 = inf) has delta = 0: it
// moves by the rotation alone.
#include "engine/scene/camera.hpp"

namespace wt {

struct WarpEquation {
  double h[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // H, acting on column vectors
  double e[3] = {0, 0, 0};

  // q for image point (u, v) (pixel units: a pixel centre is x + 0.5) and delta = 1 / z1.
  void apply(double u, double v, double delta, double q[3]) const {
    for (int i = 0; i < 3; ++i) q[i] = h[i][0] * u + h[i][1] * v + h[i][2] + delta * e[i];
  }
};

// q.z = z2 / z1: a point whose q.z is not above this lies on or behind the destination's
// eye plane and is not seen there (the warp, the flow and the filter's trajectories
// alike).
inline constexpr double kMinQz = 1e-6;

// The equation that carries points seen by `from` into `to`, in double.
WarpEquation warp_equation(const Camera& from, const Camera& to);

// 1 / depth, with 0 for the background (+inf) and for anything not positive and finite.
inline double disparity(float depth) {
  return depth > 0.0f && depth < 3.0e38f ? 1.0 / static_cast<double>(depth) : 0.0;
}

}  // namespace wt
