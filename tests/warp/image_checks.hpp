#pragma once
// Measures shared by the warp's image tests: edge masks, display-referred PSNR.
#include "engine/frame/display.hpp"
#include "engine/frame/frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace wt::testing {

// 1 where a pixel lies within `radius` pixels (Chebyshev) of a depth or id edge of the
// frame: a 4-neighbour with another id, or an inverse depth differing by more than 3 %.
inline Plane<std::uint8_t> near_edges(const Plane<float>& depth,
                                      const Plane<std::uint32_t>& id, int radius) {
  const int w = depth.width(), h = depth.height();
  Plane<std::uint8_t> edge(w, h, 0);
  auto inv = [&](int x, int y) {
    const float z = depth(x, y);
    return std::isfinite(z) ? 1.0f / z : 0.0f;
  };
  auto differs = [&](int x0, int y0, int x1, int y1) {
    if (id(x0, y0) != id(x1, y1)) return true;
    const float a = inv(x0, y0), b = inv(x1, y1);
    return std::abs(a - b) > 0.03f * std::max(a, b);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x + 1 < w && differs(x, y, x + 1, y)) ||
          (y + 1 < h && differs(x, y, x, y + 1))) {
        // Both pixels of the pair are on the edge.
        for (int yy = std::max(0, y - radius); yy <= std::min(h - 1, y + 1 + radius);
             ++yy)
          for (int xx = std::max(0, x - radius); xx <= std::min(w - 1, x + 1 + radius);
               ++xx)
            edge(xx, yy) = 1;
      }
  return edge;
}

// Display-referred PSNR (INTERFACE.md: sRGB-encoded values of the clamped colour, 0..1)
// over the pixels where use != 0 (all when null).
struct Psnr {
  double db = 0;
  std::size_t pixels = 0;
};
inline Psnr display_psnr(const Plane<V3f>& a, const Plane<V3f>& b,
                         const Plane<std::uint8_t>* use = nullptr) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (use && !(*use)[i]) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(srgb_encode(display_value(a[i][c], 1.0f))) -
                       static_cast<double>(srgb_encode(display_value(b[i][c], 1.0f)));
      sum += d * d;
    }
    ++n;
  }
  if (n == 0) return {0, 0};
  const double mse = sum / (3.0 * static_cast<double>(n));
  return {
      mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity(),
      n};
}

}  // namespace wt::testing
