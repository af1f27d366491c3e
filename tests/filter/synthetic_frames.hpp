#pragma once
// Frames of a few fronto-parallel rectangles (constant world z) ray cast analytically in
// double: exact depth and ids, a colour that is a function of the surface point (it moves
// with the flow), and a background at infinity whose colour is a function of the ray's
// direction (it moves by the rotation alone).
#include "engine/frame/frame.hpp"
#include "engine/scene/camera.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace wt::testing {

struct Panel {
  double z;               // world z of the plane
  double x0, x1, y0, y1;  // world extent
  std::uint32_t id;
  std::uint8_t material = 0;
  std::function<V3f(double x, double y)> color;  // of the world point
};

struct PanelScene {
  std::vector<Panel> panels;
  // Of the world direction (unit); null: black.
  std::function<V3f(const V3d& dir)> sky;

  Frame render(const Camera& cam, int index = 0) const {
    Frame f(index, cam);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const V3d d = cam.ray_direction(x + 0.5, y + 0.5);  // camera z = 1: t is depth
        double best = std::numeric_limits<double>::infinity();
        const Panel* hit = nullptr;
        double hx = 0, hy = 0;
        for (const Panel& p : panels) {
          if (d.z == 0) continue;
          const double t = (p.z - cam.eye.z) / d.z;
          if (!(t > 0) || !(t < best)) continue;
          const double px = cam.eye.x + t * d.x, py = cam.eye.y + t * d.y;
          if (px < p.x0 || px > p.x1 || py < p.y0 || py > p.y1) continue;
          best = t;
          hit = &p;
          hx = px;
          hy = py;
        }
        f.traced(x, y) = 1;
        if (!hit) {
          f.color(x, y) = sky ? sky(d.normalized()) : V3f(0, 0, 0);
          continue;
        }
        // Depth is the camera z of the hit (t along a direction of camera z 1).
        f.depth(x, y) = static_cast<float>(best);
        f.id(x, y) = hit->id;
        f.material(x, y) = hit->material;
        f.color(x, y) = hit->color(hx, hy);
      }
    return f;
  }
};

// A camera at eye looking along +z (world y up, image y down), 60 degrees vertical fov.
inline Camera forward_camera(const V3d& eye, int width, int height, double yaw_deg = 0) {
  const double a = yaw_deg * 3.14159265358979323846 / 180.0;
  return Camera::look_at(eye, eye + V3d(std::sin(a), 0, std::cos(a)), V3d(0, 1, 0), 60.0,
                         width, height);
}

// Pointers of a window, with nulls where `present` says so.
inline std::vector<const Frame*> window_of(const std::vector<Frame>& frames) {
  std::vector<const Frame*> w;
  for (const Frame& f : frames) w.push_back(&f);
  return w;
}

}  // namespace wt::testing
