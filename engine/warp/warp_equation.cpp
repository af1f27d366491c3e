#include "engine/warp/warp_equation.hpp"

namespace wt {

WarpEquation warp_equation(const Camera& from, const Camera& to) {
  // Camera::rotation holds the world-to-camera rows (right, down, forward): as a matrix
  // acting on column vectors its entries are rotation[i][j].
  const Imath::M33d& r1 = from.rotation;
  const Imath::M33d& r2 = to.rotation;
  double r[3][3];  // R2 R1^T
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r[i][j] = r2[i][0] * r1[j][0] + r2[i][1] * r1[j][1] + r2[i][2] * r1[j][2];
  // K1^-1 = [[1/f, 0, -cx/f], [0, 1/f, -cy/f], [0, 0, 1]].
  const double f1 = from.focal;
  double rk[3][3];  // R2 R1^T K1^-1
  for (int i = 0; i < 3; ++i) {
    rk[i][0] = r[i][0] / f1;
    rk[i][1] = r[i][1] / f1;
    rk[i][2] = r[i][2] - (r[i][0] * from.cx + r[i][1] * from.cy) / f1;
  }
  // K2 = [[f, 0, cx], [0, f, cy], [0, 0, 1]] on the left.
  WarpEquation w;
  for (int j = 0; j < 3; ++j) {
    w.h[0][j] = to.focal * rk[0][j] + to.cx * rk[2][j];
    w.h[1][j] = to.focal * rk[1][j] + to.cy * rk[2][j];
    w.h[2][j] = rk[2][j];
  }
  // The eyes' difference first, in double: the only place where absolute positions enter.
  const Imath::V3d d = from.eye - to.eye;
  double rd[3];
  for (int i = 0; i < 3; ++i) rd[i] = r2[i][0] * d.x + r2[i][1] * d.y + r2[i][2] * d.z;
  w.e[0] = to.focal * rd[0] + to.cx * rd[2];
  w.e[1] = to.focal * rd[1] + to.cy * rd[2];
  w.e[2] = rd[2];
  return w;
}

}  // namespace wt
