#pragma once
// Deterministic sample patterns: the same points for every pixel and every frame, so that
// shading is stable over time (no per-pixel noise that changes between frames).
#include <Imath/ImathVec.h>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace wt {

// Point i of an n-point Hammersley set in [0, 1)^2.
inline Imath::V2f hammersley(std::uint32_t i, std::uint32_t n) {
  std::uint32_t bits = i;
  bits = (bits << 16u) | (bits >> 16u);
  bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
  bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
  bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
  bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
  return {(static_cast<float>(i) + 0.5f) / static_cast<float>(n),
          static_cast<float>(bits) * 2.3283064365386963e-10f};
}

// Point i of the (0, 2)-sequence in base 2 (Sobol's first two dimensions: the van der
// Corput radical inverse, and the dimension of the polynomial x + 1), in [0, 1)^2. Unlike
// a Hammersley set, every prefix of it is well spread: the first 2^m points are a
// (0, m, 2)-net, one point in every elementary interval of area 2^-m.
inline Imath::V2f sobol_02(std::uint32_t i) {
  std::uint32_t x = 0, y = 0, v = 0x80000000u;
  for (std::uint32_t bit = 0; i != 0; ++bit, i >>= 1u, v ^= v >> 1u) {
    if (i & 1u) {
      x ^= 0x80000000u >> bit;
      y ^= v;
    }
  }
  return {static_cast<float>(x) * 2.3283064365386963e-10f,
          static_cast<float>(y) * 2.3283064365386963e-10f};
}

// Any two unit vectors t, b completing n to an orthonormal basis (Duff et al. 2017).
inline void orthonormal_basis(const Imath::V3f& n, Imath::V3f& t, Imath::V3f& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = Imath::V3f(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = Imath::V3f(c, sign + n.y * n.y * a, -n.y);
}

// Cosine-weighted direction on the hemisphere around n from a point of [0, 1)^2.
inline Imath::V3f cosine_hemisphere(const Imath::V2f& u, const Imath::V3f& n) {
  const float r = std::sqrt(u.x), phi = 2.0f * std::numbers::pi_v<float> * u.y;
  Imath::V3f t, b;
  orthonormal_basis(n, t, b);
  return t * (r * std::cos(phi)) + b * (r * std::sin(phi)) +
         n * std::sqrt(std::max(0.0f, 1.0f - u.x));
}

// Uniform point on a triangle from a point of [0, 1)^2 (barycentrics b1, b2).
inline Imath::V2f uniform_triangle(const Imath::V2f& u) {
  const float s = std::sqrt(u.x);
  return {1.0f - s, u.y * s};
}

}  // namespace wt
