#pragma once
// Small deterministic images for the metric's tests.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "engine/frame/plane.hpp"
#include "engine/scene/scene.hpp"

namespace wt::test {

inline float hash01(int x, int y, std::uint32_t seed) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(y) * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffffu) / 16777216.0f;
}

// Gradient, blocks and fine texture, in linear RGB around mid grey.
inline Plane<V3f> textured(int w, int h, std::uint32_t seed = 1) {
  Plane<V3f> p(w, h, V3f(0, 0, 0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = 0.3f + 0.2f * static_cast<float>(x) / static_cast<float>(w) +
                      (((x / 8 + y / 8) % 2) ? 0.1f : 0.0f) + 0.05f * hash01(x, y, seed);
      p(x, y) = V3f(v, 0.9f * v, 1.1f * v);
    }
  return p;
}

// A grey field plus a grating of `cpp` cycles per pixel along x (vertical stripes).
inline Plane<V3f> with_grating(const Plane<V3f>& base, double cpp, double amplitude) {
  Plane<V3f> p = base;
  for (int y = 0; y < p.height(); ++y)
    for (int x = 0; x < p.width(); ++x)
      p(x, y) *= static_cast<float>(1.0 + amplitude *
                                              std::cos(2.0 * std::numbers::pi * cpp * x));
  return p;
}

inline Plane<V3f> grey(int w, int h, float v) { return Plane<V3f>(w, h, V3f(v, v, v)); }

}  // namespace wt::test
