#include "engine/scene/camera.hpp"

#include "engine/util/error.hpp"

#include <cmath>
#include <numbers>

namespace wt {

using Imath::M33d;
using Imath::V2d;
using Imath::V3d;

static bool finite(const V3d& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Camera Camera::look_at(const V3d& eye, const V3d& target, const V3d& up, double fov,
                       int width, int height) {
  if (width <= 0 || height <= 0) throw Error("camera: image size must be positive");
  if (!finite(eye) || !finite(target) || !finite(up) || !std::isfinite(fov))
    throw Error("camera: eye, target, up and fov must be finite");
  if (!(fov > 0.0 && fov < 180.0))
    throw Error("camera: vertical fov must lie in (0, 180) degrees");
  V3d f = target - eye;
  const double flen = f.length();
  if (!(flen > 1e-12 * std::max(1.0, eye.length())))
    throw Error("camera: eye and target coincide");
  f /= flen;
  V3d r = f.cross(up);  // right = forward x up (y down in camera space)
  const double rlen = r.length();
  if (!(rlen > 1e-9 * up.length()) || up.length() == 0.0)
    throw Error("camera: up is parallel to the view direction");
  r /= rlen;
  const V3d d = f.cross(r);  // down completes a right-handed (right, down, forward) frame
  Camera c;
  c.width = width;
  c.height = height;
  c.eye = eye;
  c.rotation = M33d(r.x, r.y, r.z, d.x, d.y, d.z, f.x, f.y, f.z);
  c.focal = 0.5 * height / std::tan(0.5 * fov * std::numbers::pi / 180.0);
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  return c;
}

V2d Camera::project(const V3d& world, double* depth) const {
  const V3d p = world - eye;
  const double z = p.dot(forward());
  if (depth) *depth = z;
  return {cx + focal * p.dot(right()) / z, cy + focal * p.dot(down()) / z};
}

V3d Camera::unproject(double u, double v, double depth) const {
  return eye + ray_direction(u, v) * depth;
}

M33d Camera::intrinsics() const {
  // Imath matrices act on row vectors; K is stored transposed so that v * K = K v.
  return M33d(focal, 0, 0, 0, focal, 0, cx, cy, 1);
}

M33d Camera::intrinsics_inverse() const { return intrinsics().inverse(); }

}  // namespace wt
