#pragma once
// McMillan's occlusion-compatible traversal (PLAN.md, "Warping"): the destination eye
// projected into the source image (the epipole) splits the source into up to four sheets.
// Visiting each sheet toward the epipole when the destination eye lies in front of the
// source camera (w > 0), or away from it when behind (w < 0), draws every point after
// those it occludes, so that later writes win without a depth test. With the epipole at
// infinity (w near 0) the epipolar lines are parallel and one sheet is visited along
// them; with coincident eyes nothing occludes anything new and any order will do.
#include "engine/scene/camera.hpp"

#include <array>
#include <cstdint>

namespace wt {

enum class WarpOrder : std::uint8_t {
  OcclusionCompatible = 0,  // McMillan's order
  Reversed = 1,  // every sheet the wrong way round (for tests: wrong occlusions)
  Raster = 2,    // rows top to bottom, columns left to right
};

struct Epipole {
  double x = 0, y = 0;         // the destination eye in source pixels (when finite)
  double w = 0;                // its camera-space z in the source: > 0 in front
  Imath::V2d direction{0, 0};  // unit (c.x, c.y): the visiting direction at infinity
  bool at_infinity = false;    // w too small for a finite image position
  bool coincident = false;     // the eyes coincide: no parallax
};

// c = R1 (C2 - C1), epipole = K1 c / c.z.
Epipole epipole(const Camera& from, const Camera& to);

// Rows y = y_begin, y_begin + y_step, ... (y_end excluded), each row's columns likewise:
// rows outer, columns inner.
struct Sheet {
  int x_begin = 0, x_end = 0, x_step = 1;
  int y_begin = 0, y_end = 0, y_step = 1;
  bool empty() const { return x_begin == x_end || y_begin == y_end; }
};

struct Traversal {
  std::array<Sheet, 4> sheets;
  int count = 0;
};

// The sheets of a width x height source image, in the order they are visited.
Traversal traversal(const Epipole& epipole, int width, int height, WarpOrder order);

// Calls f(x, y) for every source pixel in the traversal's order.
template <class F>
void for_each_in_order(const Traversal& t, F&& f) {
  for (int s = 0; s < t.count; ++s) {
    const Sheet& sh = t.sheets[static_cast<std::size_t>(s)];
    for (int y = sh.y_begin; y != sh.y_end; y += sh.y_step)
      for (int x = sh.x_begin; x != sh.x_end; x += sh.x_step) f(x, y);
  }
}

}  // namespace wt
