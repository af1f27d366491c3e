// The turn of the shading normal that curved mirrors and glass give a ray differential
// (normal_differentials): on a tessellated sphere the interpolated vertex normals are
// (p - c) / r exactly (p is linear in the vertices), so the unit normal changes by the
// part of dp across it over |p - c|, reversed seen from inside; 0 on a flat quad.
#include "engine/scene/builder.hpp"
#include "engine/trace/surface.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace wt {
namespace {

// The normal's change for one move (the other edge left at zero).
V3f normal_differential(const Scene& scene, const SurfacePoint& s, const V3f& dp) {
  V3f d, unused;
  normal_differentials(scene, s, dp, V3f(0, 0, 0), d, unused);
  return d;
}

Scene sphere_and_quad(float radius) {
  SceneBuilder b("normal differential");
  const auto m = b.add_material(Material{});
  add_sphere(b.add_object("sphere", m), V3f(1, 2, 3), radius, 24, 12);
  add_quad(b.add_object("quad", m), V3f(-1, 0, -1), V3f(1, 0, -1), V3f(1, 0, 1),
           V3f(-1, 0, 1), 3, 3);
  return b.finish();
}

TEST(NormalDifferential, OnASphereItIsTheMoveAcrossTheNormalOverTheRadius) {
  for (float r : {0.01f, 0.5f, 40.0f}) {
    const Scene scene = sphere_and_quad(r);
    const Mesh& sphere = scene.objects[0];
    const V3f c(1, 2, 3);
    for (std::uint32_t t = 0; t < sphere.triangle_count(); t += 7) {
      const std::uint32_t* idx = &sphere.indices[3 * t];
      const V3f e1 = sphere.positions[idx[1]] - sphere.positions[idx[0]],
                e2 = sphere.positions[idx[2]] - sphere.positions[idx[0]];
      // The pole's slivers (two vertices at the pole) are not the sphere's shape.
      const float shortest = std::min({e1.length(), e2.length(), (e2 - e1).length()}),
                  longest = std::max({e1.length(), e2.length(), (e2 - e1).length()});
      if (!(shortest > 0.05f * longest)) continue;
      const V3f centre = (sphere.positions[idx[0]] + sphere.positions[idx[1]] +
                          sphere.positions[idx[2]]) /
                         3.0f;
      const V3f outward = (centre - c).normalized();
      if (!(std::abs(e1.cross(e2).normalized().dot(outward)) > 0.9f)) continue;
      // A ray toward the centre hits the outside; one from the centre, the inside.
      const SurfacePoint outside = surface_at(scene, 0, t, 1.0f / 3, 1.0f / 3, -outward);
      const SurfacePoint inside = surface_at(scene, 0, t, 1.0f / 3, 1.0f / 3, outward);
      for (const V3f& dp : {e1 * 0.01f, e2 * -0.02f, (e1 - e2) * 0.005f}) {
        const V3f across = dp - outward * outward.dot(dp);
        const V3f want = across / (centre - c).length();
        const V3f got = normal_differential(scene, outside, dp);
        const float tol = 1e-3f * want.length();
        EXPECT_NEAR(got.x, want.x, tol) << t;
        EXPECT_NEAR(got.y, want.y, tol) << t;
        EXPECT_NEAR(got.z, want.z, tol) << t;
        EXPECT_NEAR(got.dot(outside.shading_normal), 0.0f, tol);
        const V3f flipped = normal_differential(scene, inside, dp);
        EXPECT_NEAR(flipped.x, -want.x, tol) << t;
        EXPECT_NEAR(flipped.y, -want.y, tol) << t;
        EXPECT_NEAR(flipped.z, -want.z, tol) << t;
      }
    }
  }
}

TEST(NormalDifferential, AFlatQuadHasNone) {
  const Scene scene = sphere_and_quad(1.0f);
  for (std::uint32_t t = 0; t < scene.objects[1].triangle_count(); ++t) {
    for (const V3f& dir : {V3f(0, -1, 0), V3f(0, 1, 0)})
      EXPECT_EQ(normal_differential(scene, surface_at(scene, 1, t, 0.2f, 0.3f, dir),
                                    V3f(0.01f, 0, 0.02f)),
                V3f(0, 0, 0));
  }
}

TEST(RayDifferentialTransfer, CarriesThePointAlongTheRayOntoTheHitPlane) {
  // Rays from one point (dp = 0) whose direction turns by dd meet the plane y = 0 at
  // distance t where the turn moved them by t dd, slid along the ray onto the plane.
  const V3f wi = V3f(0.6f, -0.8f, 0.0f);
  const RayDifferential r{V3f(0, 0, 0), V3f(0, 0, 0), V3f(0.8f, 0.6f, 0) * 0.001f,
                          V3f(0, 0, 0.001f)};
  const RayDifferential at = transfer(r, wi, 5.0f, V3f(0, 1, 0));
  EXPECT_NEAR(at.dpdx.y, 0.0f, 1e-7f);
  EXPECT_NEAR(at.dpdy.y, 0.0f, 1e-7f);
  // Across the plane of incidence the move is t dd; in it, stretched by 1 / cos.
  EXPECT_NEAR(at.dpdy.z, 0.005f, 1e-7f);
  EXPECT_NEAR(at.dpdx.length(), 0.005f / 0.8f, 1e-6f);
  EXPECT_EQ(at.dddx, r.dddx);
  // A tangent ray stays finite.
  const RayDifferential grazing = transfer(r, V3f(1, 0, 0), 5.0f, V3f(0, 1, 0));
  EXPECT_TRUE(std::isfinite(grazing.dpdx.x) && std::isfinite(grazing.dpdy.z));
}

// The refracted direction as the integrator makes it, for the finite differences below.
V3f refract(const V3f& wi, const V3f& n, float eta) {
  const float cos_i = -wi.dot(n);
  const float cos_t = std::sqrt(1.0f - eta * eta * (1.0f - cos_i * cos_i));
  return (wi * eta + n * (eta * cos_i - cos_t)).normalized();
}

// The change of a direction per unit step, by central differences (steps of 1e-3: the
// directions are smooth there).
template <class F>
V3f central_difference(F&& f, float h) {
  return (f(h) - f(-h)) / (2.0f * h);
}

TEST(DirectionDifferentials, MatchFiniteDifferencesOfReflectionAndRefraction) {
  const V3f n = V3f(0.1f, 1.0f, -0.2f).normalized();
  // The incoming direction and its change across the ray, the normal's change across
  // the normal (a curved surface).
  const V3f wi = V3f(0.5f, -0.8f, 0.3f).normalized();
  const V3f dwi = (V3f(1, 0, 0) - wi * wi.x).normalized() * 0.7f;
  const V3f dn = (V3f(0, 0, 1) - n * n.z).normalized() * 1.3f;
  auto at = [&](float h) {
    return std::pair{(wi + dwi * h).normalized(), (n + dn * h).normalized()};
  };
  const float h = 1e-3f;
  {
    const V3f want = central_difference(
        [&](float e) {
          const auto [w, m] = at(e);
          return w - m * (2.0f * w.dot(m));
        },
        h);
    const V3f got = reflected_differential(wi, n, dwi, dn);
    EXPECT_NEAR((got - want).length(), 0.0f, 2e-3f * want.length()) << got << want;
  }
  // Entering glass (eta 1 / 1.5) and leaving it (1.5, below the critical angle).
  for (float eta : {1.0f / 1.5f, 1.5f}) {
    const V3f w0 = eta > 1.0f ? V3f(0.3f, -0.9f, 0.1f).normalized() : wi;
    const V3f dw0 = (V3f(1, 0, 0) - w0 * w0.x).normalized() * 0.7f;
    const float cos_i = -w0.dot(n);
    const float cos_t = std::sqrt(1.0f - eta * eta * (1.0f - cos_i * cos_i));
    ASSERT_GT(cos_t, 0.3f);  // far from the critical angle: no clamp
    const V3f want = central_difference(
        [&](float e) {
          return refract((w0 + dw0 * e).normalized(), (n + dn * e).normalized(), eta);
        },
        h);
    const V3f got = refracted_differential(w0, n, eta, cos_i, cos_t, dw0, dn);
    EXPECT_NEAR((got - want).length(), 0.0f, 2e-3f * want.length())
        << "eta " << eta << ": " << got << " " << want;
  }
  // At the critical angle (cos_t = 0) the magnification is clamped: finite, at most
  // 16 times the change of cos_i (plus the other terms).
  const float eta = 1.5f, cos_i = std::sqrt(1.0f - 1.0f / (eta * eta));
  const V3f w_c = (n * -cos_i + (V3f(1, 0, 0) - n * n.x).normalized() *
                                    std::sqrt(1.0f - cos_i * cos_i))
                      .normalized();
  const V3f grazing = refracted_differential(w_c, n, eta, -w_c.dot(n), 0.0f, dwi, dn);
  EXPECT_TRUE(std::isfinite(grazing.length()));
  EXPECT_LT(grazing.length(), 16.0f * eta * (dwi.length() + dn.length()) + 10.0f);
}

}  // namespace
}  // namespace wt
