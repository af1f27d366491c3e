#pragma once
// A pinhole camera. Camera space: x right, y down, z forward (the view axis), so that the
// intrinsic matrix K is the usual one and pixel centres sit at (x + 0.5, y + 0.5).
// "Depth" everywhere in the project is the camera-space z of a point (eye-space depth
// along the view axis), the z of McMillan's warp equation.
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

namespace wt {

struct Camera {
  int width = 0;
  int height = 0;
  Imath::V3d eye{0, 0, 0};
  Imath::M33d rotation;   // world to camera: rows are right, down, forward
  double focal = 1;       // pixels (fx = fy)
  double cx = 0, cy = 0;  // principal point in pixels

  // vertical_fov in degrees, 0 < fov < 180; up must not be parallel to target - eye.
  // Throws wt::Error on a degenerate camera.
  static Camera look_at(const Imath::V3d& eye, const Imath::V3d& target,
                        const Imath::V3d& up, double vertical_fov_deg, int width,
                        int height);

  Imath::V3d forward() const { return {rotation[2][0], rotation[2][1], rotation[2][2]}; }
  Imath::V3d right() const { return {rotation[0][0], rotation[0][1], rotation[0][2]}; }
  Imath::V3d down() const { return {rotation[1][0], rotation[1][1], rotation[1][2]}; }

  // World direction through image point (u, v) (pixel units, not normalised) scaled so
  // that its camera-space z is 1: a hit at ray parameter t has depth t. (Inline: every
  // primary ray of a packet asks for one.)
  Imath::V3d ray_direction(double u, double v) const {
    const double x = (u - cx) / focal, y = (v - cy) / focal;
    return right() * x + down() * y + forward();
  }
  // Camera-space coordinates of a world point.
  Imath::V3d to_camera(const Imath::V3d& world) const {
    const Imath::V3d p = world - eye;
    return {p.dot(right()), p.dot(down()), p.dot(forward())};
  }
  // Image point (u, v) of a world point; depth receives its camera z (<= 0: behind).
  Imath::V2d project(const Imath::V3d& world, double* depth = nullptr) const;
  // World point at image point (u, v) and depth.
  Imath::V3d unproject(double u, double v, double depth) const;
  // K and its inverse (pixels <-> normalised image coordinates).
  Imath::M33d intrinsics() const;
  Imath::M33d intrinsics_inverse() const;
};

// The same eye, orientation and focal length: a camera at rest sees exactly what it saw
// (the hybrid reuses the keyframe then, without a warp).
inline bool same_pose(const Camera& a, const Camera& b) {
  return a.eye == b.eye && a.rotation == b.rotation && a.focal == b.focal;
}

}  // namespace wt
