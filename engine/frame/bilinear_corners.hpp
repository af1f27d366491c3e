#pragma once
// The pixel centres around an image point, with their bilinear weights: how a frame's
// values are read between its samples (the coverage resolve's sub-samples, the
// keyframes' shading at a re-traced ray's hit), each caller keeping the corners that show
// the surface it looks for.
#include <cmath>

namespace wt {

// visit(x, y, weight) for each of the (up to four) pixel centres around image point
// (u, v) (pixel units, a centre at x + 0.5) that lie inside a width x height image and
// weigh more than 0, row by row. u and v must be finite and near the image.
template <class Visit>
void for_bilinear_corners(double u, double v, int width, int height, Visit&& visit) {
  const double fx = u - 0.5, fy = v - 0.5;
  const int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
  const auto ax = static_cast<float>(fx - cx), ay = static_cast<float>(fy - cy);
  for (int j = 0; j < 2; ++j)
    for (int l = 0; l < 2; ++l) {
      const int qx = cx + l, qy = cy + j;
      if (qx < 0 || qy < 0 || qx >= width || qy >= height) continue;
      const float wt = (l ? ax : 1.0f - ax) * (j ? ay : 1.0f - ay);
      if (wt > 0.0f) visit(qx, qy, wt);
    }
}

}  // namespace wt
