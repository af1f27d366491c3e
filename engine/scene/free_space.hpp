#pragma once
// Where a camera may go in a scene that comes without a path: a coarse occupancy grid of
// its triangles (64 cells on the longest side, a cell marked where a triangle passes
// through it), and the default path built on it: a walk through free space at eye height
// for a scene closed above (a room, a hall), an orbit from outside for an object or an
// open landscape.
#include "engine/scene/camera_path.hpp"
#include "engine/scene/scene.hpp"

#include <cstdint>
#include <vector>

namespace wt {

class OccupancyGrid {
 public:
  explicit OccupancyGrid(const Scene& scene, int cells_on_longest_side = 64);
  // The cell of p, clamped to the grid.
  Imath::V3i cell(const Imath::V3d& p) const;
  bool occupied(const Imath::V3i& c) const;
  // No triangle within `clearance` cells of c (outside the grid counts as free).
  bool free(const Imath::V3i& c, int clearance) const;
  bool free_at(const Imath::V3d& p, int clearance) const { return free(cell(p), clearance); }
  Imath::V3i size() const { return n_; }
  double cell_size() const { return cell_; }
  const Imath::Box3d& bounds() const { return box_; }

 private:
  Imath::Box3d box_;
  double cell_ = 1;
  Imath::V3i n_{1, 1, 1};
  std::vector<std::uint8_t> occupied_;
};

struct DefaultPath {
  CameraPath path;
  // "walk" (the built-in walk, clear of the scene), "free walk" (the longest free run at
  // eye height) or "orbit" (from outside).
  const char* kind = "walk";
};

// The path for a scene without one (y-up world). A scene closed above the eye height over
// 60 % of its plan (a room, a hall) is walked inside: the built-in walk (default_path)
// when it stays a cell away from every triangle, else the longest straight run of free
// cells at eye height. A scene open above (an object, a landscape), or a room with no
// free run, is orbited once from outside, looking at the centre of its bounds.
DefaultPath free_space_path(const Scene& scene);

}  // namespace wt
