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

  // What the ray through image point (u, v) of cam sees (pixel units, centres at x +
  // 0.5): depth (camera z; +inf for the sky), id, material and colour.
  struct Hit {
    float depth = std::numeric_limits<float>::infinity();
    std::uint32_t id = 0;
    std::uint8_t material = 0;
    V3f color{0, 0, 0};
  };
  Hit cast(const Camera& cam, double u, double v) const {
    const V3d d = cam.ray_direction(u, v);  // camera z = 1: t is depth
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
    Hit h;
    if (!hit) {
      h.color = sky ? sky(d.normalized()) : V3f(0, 0, 0);
      return h;
    }
    h.depth = static_cast<float>(best);
    h.id = hit->id;
    h.material = hit->material;
    h.color = hit->color(hx, hy);
    return h;
  }

  Frame render(const Camera& cam, int index = 0) const {
    Frame f(index, cam);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Hit h = cast(cam, x + 0.5, y + 0.5);
        f.traced(x, y) = 1;
        f.color(x, y) = h.color;
        if (h.id == 0 && !(h.depth < std::numeric_limits<float>::infinity())) continue;
        f.depth(x, y) = h.depth;
        f.id(x, y) = h.id;
        f.material(x, y) = h.material;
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
