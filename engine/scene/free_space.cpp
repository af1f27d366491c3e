#include "engine/scene/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wt {

using Imath::V3d;
using Imath::V3i;

OccupancyGrid::OccupancyGrid(const Scene& scene, int cells) {
  for (const Mesh& m : scene.objects)
    for (const V3f& p : m.positions) box_.extendBy(V3d(p.x, p.y, p.z));
  if (box_.isEmpty()) box_.extendBy(V3d(0, 0, 0));
  const V3d size = box_.size();
  const double longest = std::max({size.x, size.y, size.z});
  cell_ = longest > 0 ? longest / cells : 1.0;
  for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(std::ceil(size[a] / cell_)));
  occupied_.assign(static_cast<std::size_t>(n_.x) * n_.y * n_.z, 0);
  // Each triangle marks the cells of points spread over it no farther apart than half a
  // cell: conservative enough for a camera's clearance, linear in the scene's area.
  for (const Mesh& m : scene.objects)
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const V3f& fa = m.positions[m.indices[t]];
      const V3f& fb = m.positions[m.indices[t + 1]];
      const V3f& fc = m.positions[m.indices[t + 2]];
      const V3d a(fa.x, fa.y, fa.z), b(fb.x, fb.y, fb.z), c(fc.x, fc.y, fc.z);
      const double edge = std::max({(b - a).length(), (c - a).length(), (c - b).length()});
      const int steps = std::clamp(static_cast<int>(std::ceil(2 * edge / cell_)), 1, 4096);
      for (int i = 0; i <= steps; ++i)
        for (int j = 0; i + j <= steps; ++j) {
          const double u = static_cast<double>(i) / steps, v = static_cast<double>(j) / steps;
          const V3i k = cell(a + (b - a) * u + (c - a) * v);
          occupied_[(static_cast<std::size_t>(k.z) * n_.y + k.y) * n_.x + k.x] = 1;
        }
    }
}

V3i OccupancyGrid::cell(const V3d& p) const {
  V3i c;
  for (int a = 0; a < 3; ++a)
    c[a] = std::clamp(static_cast<int>(std::floor((p[a] - box_.min[a]) / cell_)), 0,
                      n_[a] - 1);
  return c;
}

bool OccupancyGrid::occupied(const V3i& c) const {
  if (c.x < 0 || c.y < 0 || c.z < 0 || c.x >= n_.x || c.y >= n_.y || c.z >= n_.z)
    return false;
  return occupied_[(static_cast<std::size_t>(c.z) * n_.y + c.y) * n_.x + c.x] != 0;
}

bool OccupancyGrid::free(const V3i& c, int clearance) const {
  for (int z = c.z - clearance; z <= c.z + clearance; ++z)
    for (int y = c.y - clearance; y <= c.y + clearance; ++y)
      for (int x = c.x - clearance; x <= c.x + clearance; ++x)
        if (occupied(V3i(x, y, z))) return false;
  return true;
}

namespace {

constexpr int kClearance = 1;  // cells between the camera and the nearest triangle
constexpr double kClosedAbove = 0.6;  // share of the plan under a ceiling: an interior

bool path_is_free(const CameraPath& path, const OccupancyGrid& grid) {
  for (int f = 0; f < path.frame_count(); ++f)
    if (!grid.free_at(path.pose(f).eye, kClearance)) return false;
  return true;
}

// Share of the grid's columns with a triangle above the eye height: a room's ceiling
// covers most of them, an object or a landscape few.
double closed_above(const OccupancyGrid& grid, int eye_row) {
  const V3i n = grid.size();
  int closed = 0;
  for (int z = 0; z < n.z; ++z)
    for (int x = 0; x < n.x; ++x)
      for (int y = eye_row + 1; y < n.y; ++y)
        if (grid.occupied(V3i(x, y, z))) {
          ++closed;
          break;
        }
  return static_cast<double>(closed) / (static_cast<double>(n.x) * n.z);
}

CameraPath walk(const V3d& from, const V3d& to, const char* origin) {
  const V3d dir = (to - from).normalized();
  const V3d side = dir.cross(V3d(0, 1, 0)).normalized();
  std::vector<PathKey> keys;
  const double yaw_deg[] = {5.0, 0.0, -5.0, -10.0};  // the built-in walk's gentle turn
  const double frames[] = {0.0, 20.0, 40.0, 59.0};
  for (int k = 0; k < 4; ++k) {
    const double t = frames[k] / frames[3];
    const double yaw = yaw_deg[k] * std::numbers::pi / 180.0;
    PathKey key;
    key.frame = frames[k];
    key.eye = from + (to - from) * t;
    key.target = key.eye + (dir * std::cos(yaw) + side * std::sin(yaw));
    keys.push_back(key);
  }
  return CameraPath(std::move(keys), 30.0, origin);
}

// The longest run of free cells along a row of the grid at eye height (rows along x and
// along z, every other one), walked over its middle 80 %.
bool longest_free_walk(const OccupancyGrid& grid, int eye_row, CameraPath* out) {
  const V3i n = grid.size();
  int best = 0;
  V3i best_from, best_to;
  for (int axis : {2, 0}) {
    const int across = axis == 2 ? 0 : 2;
    for (int k = 1; k < n[across] - 1; k += 2) {
      int run = 0;
      for (int i = 0; i <= n[axis]; ++i) {
        V3i c;
        c.y = eye_row;
        c[axis] = i;
        c[across] = k;
        const bool ok = i < n[axis] && grid.free(c, kClearance);
        if (ok) {
          ++run;
          continue;
        }
        if (run > best) {
          best = run;
          best_to = c;
          best_to[axis] = i - 1;
          best_from = best_to;
          best_from[axis] = i - run;
        }
        run = 0;
      }
    }
  }
  if (best < 4) return false;
  const auto centre = [&](const V3i& c) {
    return grid.bounds().min + V3d(c.x + 0.5, c.y + 0.5, c.z + 0.5) * grid.cell_size();
  };
  const V3d a = centre(best_from), b = centre(best_to);
  *out = walk(a + (b - a) * 0.1, a + (b - a) * 0.9, "default path (free-space walk)");
  return true;
}

// Once round the bounds from outside, a little from above, looking at their centre:
// the bounding sphere fits the 60 degree view.
CameraPath orbit(const Imath::Box3d& b) {
  const V3d c = b.center();
  const double r = std::max(0.5 * b.size().length(), 1e-3);
  const double distance = r / std::sin(30.0 * std::numbers::pi / 180.0) * 1.1;
  std::vector<PathKey> keys;
  for (int k = 0; k <= 12; ++k) {
    const double a = 2 * std::numbers::pi * k / 12.0;
    PathKey key;
    key.frame = 10.0 * k;  // 121 frames, 4 s at 30 fps
    key.eye = c + V3d(std::sin(a), 0.35, std::cos(a)) * distance;
    key.target = c;
    keys.push_back(key);
  }
  return CameraPath(std::move(keys), 30.0, "default path (orbit)");
}

}  // namespace

DefaultPath free_space_path(const Scene& scene) {
  const Imath::Box3f bf = scene.bounds();
  DefaultPath d;
  d.path = default_path(bf, V3d(0, 1, 0));
  const OccupancyGrid grid(scene);
  // Closed above the eye over most of its plan: a room, walked inside. Open: an object
  // (a car, whose hollow body the walk would enter) or a landscape, orbited.
  const int eye_row = grid.cell(d.path.pose(0).eye).y;
  if (closed_above(grid, eye_row) >= kClosedAbove) {
    if (path_is_free(d.path, grid)) return d;
    CameraPath w;
    if (longest_free_walk(grid, eye_row, &w)) {
      d.path = std::move(w);
      d.kind = "free walk";
      return d;
    }
  }
  d.path = orbit(grid.bounds());
  d.kind = "orbit";
  return d;
}

}  // namespace wt
