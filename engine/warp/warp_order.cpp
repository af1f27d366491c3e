#include "engine/warp/warp_order.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

Epipole epipole(const Camera& from, const Camera& to) {
  Epipole ep;
  const Imath::V3d d = to.eye - from.eye;
  const Imath::V3d c(
      from.rotation[0][0] * d.x + from.rotation[0][1] * d.y + from.rotation[0][2] * d.z,
      from.rotation[1][0] * d.x + from.rotation[1][1] * d.y + from.rotation[1][2] * d.z,
      from.rotation[2][0] * d.x + from.rotation[2][1] * d.y + from.rotation[2][2] * d.z);
  ep.w = c.z;
  const double scale =
      std::max({1.0, std::abs(from.eye.x), std::abs(from.eye.y), std::abs(from.eye.z)});
  if (c.length() <= 1e-13 * scale) {
    ep.coincident = true;
    return ep;
  }
  const double planar = std::hypot(c.x, c.y);
  if (planar > 0) ep.direction = Imath::V2d(c.x / planar, c.y / planar);
  // Beyond 1e7 focal lengths the epipole is as good as at infinity (and would overflow
  // as w goes to 0); the single-sheet order is then exact.
  if (std::abs(c.z) * 1e7 <= planar) {
    ep.at_infinity = true;
    return ep;
  }
  ep.x = from.cx + from.focal * c.x / c.z;
  ep.y = from.cy + from.focal * c.y / c.z;
  return ep;
}

namespace {
// Pixels whose centre lies before `e` on an axis: [0, split).
int split_at(double e, int size) {
  const double s = std::ceil(e - 0.5);
  return static_cast<int>(std::clamp(s, 0.0, static_cast<double>(size)));
}
}  // namespace

Traversal traversal(const Epipole& ep, int width, int height, WarpOrder order) {
  Traversal t;
  if (order == WarpOrder::Raster || ep.coincident) {
    t.sheets[0] = Sheet{0, width, 1, 0, height, 1};
    t.count = 1;
    return t;
  }
  const bool reversed = order == WarpOrder::Reversed;
  if (ep.at_infinity) {
    // Along +(c.x, c.y): the limit of "toward the epipole" for w -> 0+ and of "away from
    // it" for w -> 0-, which agree.
    bool forward_x = ep.direction.x >= 0, forward_y = ep.direction.y >= 0;
    if (reversed) {
      forward_x = !forward_x;
      forward_y = !forward_y;
    }
    Sheet s;
    s.x_begin = forward_x ? 0 : width - 1;
    s.x_end = forward_x ? width : -1;
    s.x_step = forward_x ? 1 : -1;
    s.y_begin = forward_y ? 0 : height - 1;
    s.y_end = forward_y ? height : -1;
    s.y_step = forward_y ? 1 : -1;
    t.sheets[0] = s;
    t.count = 1;
    return t;
  }
  const bool toward = (ep.w > 0) != reversed;
  const int kx = split_at(ep.x, width), ky = split_at(ep.y, height);
  // A range [lo, hi) visited toward `hi` (the epipole) or away from it.
  struct Range {
    int begin, end, step;
  };
  auto toward_hi = [&](int lo, int hi) {
    return toward ? Range{lo, hi, 1} : Range{hi - 1, lo - 1, -1};
  };
  auto toward_lo = [&](int lo, int hi) {
    return toward ? Range{hi - 1, lo - 1, -1} : Range{lo, hi, 1};
  };
  const Range xs[2] = {toward_hi(0, kx), toward_lo(kx, width)};
  const Range ys[2] = {toward_hi(0, ky), toward_lo(ky, height)};
  for (const Range& yr : ys)
    for (const Range& xr : xs) {
      const Sheet s{xr.begin, xr.end, xr.step, yr.begin, yr.end, yr.step};
      if (!s.empty()) t.sheets[static_cast<std::size_t>(t.count++)] = s;
    }
  return t;
}

}  // namespace wt
