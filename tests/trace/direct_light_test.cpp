// The direct light's closed form (engine/trace/direct_light.cpp): the unoccluded
// irradiance of quads (two coplanar triangles merged into one emitter), of folded pairs
// (left as two) and of emitters cut by a point's horizon, against numerical integration;
// and its arc tangent (engine/util/vector_angle.hpp) against the C library's, at its edges.
#include "engine/scene/builder.hpp"
#include "engine/trace/direct_light.hpp"
#include "engine/trace/embree_scene.hpp"
#include "engine/util/vector_angle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace wt {
namespace {

TEST(VectorAngle, MatchesAtan2WithinARelativeTenToTheMinusThirteen) {
  double worst = 0;
  // Angles across [0, pi] (both octant boundaries and the tan(pi / 8) switch included)
  // at magnitudes from denormal to huge.
  for (double scale : {1e-310, 1e-200, 1e-8, 1.0, 3.7e5, 1e200}) {
    for (int k = 0; k <= 4000; ++k) {
      const double angle = std::numbers::pi * k / 4000.0;
      const double s = std::sin(angle) * scale, c = std::cos(angle) * scale;
      if (s < 0) continue;
      const double want = std::atan2(s, c), got = vector_angle(s, c);
      ASSERT_GE(got, 0.0);
      ASSERT_LE(got, std::numbers::pi);
      if (want > 0) worst = std::max(worst, std::abs(got - want) / want);
      else ASSERT_EQ(got, 0.0) << s << " " << c;
    }
  }
  std::printf("worst relative error %.3g\n", worst);
  EXPECT_LT(worst, 1e-13);
}

TEST(VectorAngle, EdgesAsAtan2) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(vector_angle(0.0, 0.0), 0.0);
  EXPECT_EQ(vector_angle(0.0, 2.0), 0.0);
  EXPECT_EQ(vector_angle(0.0, -2.0), std::numbers::pi);
  EXPECT_EQ(vector_angle(0.0, -0.0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(vector_angle(3.0, 0.0), 0.5 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(vector_angle(1.0, 1.0), 0.25 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(vector_angle(1.0, -1.0), 0.75 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(vector_angle(inf, 1.0), 0.5 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(vector_angle(1.0, inf), 0.0);
  EXPECT_DOUBLE_EQ(vector_angle(1.0, -inf), std::numbers::pi);
  EXPECT_TRUE(std::isnan(vector_angle(nan, 1.0)));
  EXPECT_TRUE(std::isnan(vector_angle(1.0, nan)));
  // A tiny angle keeps its digits (far, small emitters).
  EXPECT_NEAR(vector_angle(1e-12, 1.0) / 1e-12, 1.0, 1e-13);
}

// The irradiance at p (normal n) from emitters of unit radiance: the cosine-weighted
// solid angle, by the midpoint rule over each triangle (subdivided 400 x 400 in its
// barycentric grid).
double integrated_irradiance(const Scene& scene, const V3d& p, const V3d& n) {
  double e = 0;
  for (const Mesh& m : scene.objects) {
    if (scene.materials[m.material].kind != MaterialClass::Emissive) continue;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const V3f &fa = m.positions[m.indices[3 * t]], &fb = m.positions[m.indices[3 * t + 1]],
                &fc = m.positions[m.indices[3 * t + 2]];
      const V3d a(fa.x, fa.y, fa.z), b(fb.x, fb.y, fb.z), c(fc.x, fc.y, fc.z);
      const V3d cr = (b - a).cross(c - a);
      const V3d nl = cr.normalized();
      constexpr int kN = 400;
      const double cell = 0.5 * cr.length() / (kN * kN);
      for (int i = 0; i < kN; ++i)
        for (int j = 0; i + j < kN; ++j)
          for (int up = 0; up < 2; ++up) {
            if (up && i + j + 1 >= kN) continue;
            // The centroid of a small triangle of the grid.
            const double u = up ? (i + 2.0 / 3.0) / kN : (i + 1.0 / 3.0) / kN;
            const double v = up ? (j + 2.0 / 3.0) / kN : (j + 1.0 / 3.0) / kN;
            const V3d q = a + (b - a) * u + (c - a) * v;
            const V3d d = q - p;
            const double r2 = d.length2(), r = std::sqrt(r2);
            const double cp = n.dot(d) / r, cl = -nl.dot(d) / r;
            if (cp > 0 && cl > 0) e += cp * cl / r2 * cell;
          }
    }
  }
  return e;
}

Scene emitters(const std::vector<std::vector<V3f>>& polygons) {
  SceneBuilder b("lights");
  Material light;
  light.kind = MaterialClass::Emissive;
  light.emission = V3f(1, 1, 1);
  const auto mat = b.add_material(light);
  for (const auto& poly : polygons) {
    Mesh& m = b.add_object("light", mat);
    for (const V3f& v : poly) {
      m.positions.push_back(v);
      m.normals.push_back(V3f(0, -1, 0));
    }
    // A fan: (0 1 2), (0 2 3), ...
    for (std::uint32_t k = 1; k + 1 < poly.size(); ++k) {
      m.indices.push_back(0);
      m.indices.push_back(k);
      m.indices.push_back(k + 1);
    }
  }
  return b.finish();
}

TEST(DirectLight, QuadsFoldsAndHorizonsGiveTheIntegratedIrradiance) {
  // Facing down: counter-clockwise seen from below.
  const std::vector<V3f> square = {V3f(-0.5f, 2, -0.5f), V3f(0.5f, 2, -0.5f),
                                   V3f(0.5f, 2, 0.5f), V3f(-0.5f, 2, 0.5f)};
  // A skewed quad (a parallelogram), and a pair folded along its diagonal (two emitters).
  const std::vector<V3f> skewed = {V3f(1.0f, 1.5f, -0.3f), V3f(2.2f, 1.5f, -0.1f),
                                   V3f(2.6f, 1.5f, 0.9f), V3f(1.4f, 1.5f, 0.7f)};
  const std::vector<V3f> folded = {V3f(-2.5f, 1.8f, -0.5f), V3f(-1.5f, 1.8f, -0.5f),
                                   V3f(-1.5f, 1.4f, 0.5f), V3f(-2.5f, 2.2f, 0.5f)};
  struct Case {
    V3f p, n;
  };
  const std::vector<Case> cases = {
      {V3f(0, 0, 0), V3f(0, 1, 0)},
      {V3f(0.3f, 1.2f, -0.2f), V3f(0, 1, 0)},
      // Tilted: parts of the emitters lie below the horizon and are clipped.
      {V3f(0.5f, 1.0f, 0.1f), V3f(0.8f, 0.6f, 0).normalized()},
      {V3f(1.8f, 1.2f, 0.3f), V3f(-0.6f, 0.3f, 0.74f).normalized()},
      {V3f(-2.0f, 0.2f, 0), V3f(0, 1, 0)},
      // Far away: small angles.
      {V3f(30, -40, 25), V3f(-0.5f, 0.7f, -0.5f).normalized()},
  };
  // One emitter per scene: none shadows another (the integral knows no occlusion).
  for (const std::vector<V3f>* polygon : {&square, &skewed, &folded}) {
    const Scene scene = emitters({*polygon});
    const EmbreeScene embree(scene, 1, nullptr);
    const DirectLight direct(scene, embree.handle(), 64);
    for (const Case& c : cases) {
      const double truth = integrated_irradiance(
          scene, V3d(c.p.x, c.p.y, c.p.z), V3d(c.n.x, c.n.y, c.n.z));
      const float e = direct.irradiance(c.p, c.n).x;
      // Unoccluded, the ratio estimator is the closed form: exact to float precision
      // (the quadrature's own error is below 1e-5 here).
      EXPECT_NEAR(e, truth, 1e-4 * truth + 1e-9) << c.p << " " << c.n;
    }
  }
}

}  // namespace
}  // namespace wt
