#pragma once
// Scenes of rectangles ray cast analytically in double: exact depth, ids and a smooth,
// view-independent colour (a function of the point on its rectangle), so that a warp or
// a flow can be checked against the truth of any camera, at any distance from the origin.
#include "engine/frame/frame.hpp"
#include "engine/scene/camera.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace wt::testing {

struct Rect {
  V3d origin;     // centre
  V3d a, b;       // unit, orthogonal in-plane axes
  double ha, hb;  // half extents (infinity: an unbounded plane)
  std::uint32_t id;
};

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  const Rect* rect = nullptr;
  double s = 0, r = 0;  // in-plane coordinates
};

class SyntheticScene {
 public:
  std::vector<Rect> rects;

  void add(const V3d& origin, const V3d& a, const V3d& b, double ha, double hb) {
    rects.push_back(Rect{origin, a.normalized(), b.normalized(), ha, hb,
                         static_cast<std::uint32_t>(rects.size() + 1)});
  }
  // Every rectangle moved by `offset` (the 10 km case).
  SyntheticScene moved(const V3d& offset) const {
    SyntheticScene s = *this;
    for (Rect& r : s.rects) r.origin += offset;
    return s;
  }

  // First hit along eye + t dir, t > t_min.
  Hit cast(const V3d& eye, const V3d& dir, double t_min = 0) const {
    Hit best;
    for (const Rect& rc : rects) {
      const V3d n = rc.a.cross(rc.b);
      const double denom = n.dot(dir);
      if (denom == 0) continue;
      const double t = n.dot(rc.origin - eye) / denom;
      if (!(t > t_min) || !(t < best.t)) continue;
      const V3d p = (eye - rc.origin) + dir * t;
      const double s = p.dot(rc.a), r = p.dot(rc.b);
      if (std::abs(s) > rc.ha || std::abs(r) > rc.hb) continue;
      best = Hit{t, &rc, s, r};
    }
    return best;
  }

  static V3f color_of(const Hit& h) {
    const double k = 2.0 * 3.14159265358979 / 4.0;  // band-limited: periods of metres
    const double id = static_cast<double>(h.rect->id);
    return V3f(static_cast<float>(0.45 + 0.25 * std::sin(k * h.s + id)),
               static_cast<float>(0.45 + 0.25 * std::cos(0.8 * k * h.r + 2 * id)),
               static_cast<float>(0.3 + 0.1 * id / (1 + id) +
                                  0.15 * std::sin(0.6 * k * (h.s + h.r))));
  }

  // A frame as the tracer would give it: the pixel centre's hit (depth = camera z, since
  // ray_direction has camera z = 1).
  Frame render(const Camera& cam, int index = 0) const {
    Frame f(index, cam);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Hit h = cast(cam.eye, cam.ray_direction(x + 0.5, y + 0.5));
        f.traced(x, y) = 1;
        if (!h.rect) continue;
        f.depth(x, y) = static_cast<float>(h.t);
        f.id(x, y) = h.rect->id;
        f.color(x, y) = color_of(h);
        const V3d n = h.rect->a.cross(h.rect->b);
        f.normal(x, y) = V3f(static_cast<float>(n.x), static_cast<float>(n.y),
                             static_cast<float>(n.z));
      }
    return f;
  }
};

// A far wall, a floor, and two rectangles in front of the wall at different depths that
// overlap in the image: plenty of occlusion, disocclusion and a grazing floor.
inline SyntheticScene overlapping_boards() {
  SyntheticScene s;
  const V3d x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  s.add(V3d(0, 0, 12), x, y, 40, 40);  // back wall, facing -z
  s.add(V3d(0, 1.5, 5), x, z, 40, 6);  // floor (+y is down), ending 1 m short of the wall
  s.add(V3d(-0.6, 0, 6), x, y, 0.9, 0.8);    // board 1
  s.add(V3d(0.4, -0.3, 4), x, y, 0.5, 0.5);  // board 2, nearer, overlapping board 1
  s.add(V3d(1.2, 0.4, 3), V3d(1, 0, 1), y, 0.3, 0.6);  // a slanted narrow board, nearest
  return s;
}

inline Camera look(const V3d& eye, const V3d& target, int w, int h, double fov = 60) {
  return Camera::look_at(eye, target, V3d(0, -1, 0), fov, w, h);
}

}  // namespace wt::testing
