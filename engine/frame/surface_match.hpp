#pragma once
// Whether a primary hit lies on the surface a frame's pixel shows: the rule that the
// coverage antialiasing (which rooks leave the centre's surface) and the visibility
// probes (which derived pixels show another surface than the trace) share.
#include "engine/frame/frame.hpp"
#include "engine/frame/primary_hit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wt {

inline bool is_background(float depth) {
  return !(depth < std::numeric_limits<float>::infinity());
}

// The depth change per pixel of the surface at (x, y): per axis the smaller one-sided
// difference to a neighbour of the same object (the surface's own slope, not the jump at
// a silhouette next door), summed over the axes.
inline float surface_slope(const Frame& f, int x, int y) {
  const int w = f.width(), h = f.height();
  const float own = f.depth(x, y);
  if (is_background(own)) return 0.0f;
  const std::uint32_t id = f.id(x, y);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  auto axis = [&](int dx, int dy) {
    float best = kInf;
    for (int s : {-1, 1}) {
      const int xx = x + s * dx, yy = y + s * dy;
      if (xx < 0 || yy < 0 || xx >= w || yy >= h || f.id(xx, yy) != id) continue;
      const float d = f.depth(xx, yy);
      if (!is_background(d)) best = std::min(best, std::abs(d - own));
    }
    return best < kInf ? best : 0.0f;
  };
  return axis(1, 0) + axis(0, 1);
}

// Whether `hit` lies on the surface of object `id` at `depth` (slope: its depth change
// per pixel), `reach` pixels from where that depth was taken, seen after `bounces`
// mirror and glass hits (a wall seen directly and the same wall in a mirror are two
// surfaces: they differ in colour).
inline bool on_surface(std::uint32_t id, float depth, float slope, const PrimaryHit& hit,
                       float tolerance, float reach, std::uint8_t bounces = 0) {
  if (hit.id != id || hit.bounces != bounces) return false;
  if (is_background(depth) || is_background(hit.depth))
    return is_background(depth) && is_background(hit.depth);
  return std::abs(hit.depth - depth) <= tolerance * depth + slope * reach;
}

}  // namespace wt
