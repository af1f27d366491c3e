// The curvature that curved mirrors and glass give a ray cone (surface_curvature): on a
// tessellated sphere of radius r it is 1 / r seen from outside and -1 / r from inside
// (exactly, since a sphere's normals are (p - c) / r), 0 on a flat quad and on
// flat-shaded triangles.
#include "engine/scene/builder.hpp"
#include "engine/trace/surface.hpp"

#include <gtest/gtest.h>

namespace wt {
namespace {

Scene sphere_and_quad(float radius) {
  SceneBuilder b("curvature");
  const auto m = b.add_material(Material{});
  add_sphere(b.add_object("sphere", m), V3f(1, 2, 3), radius, 24, 12);
  add_quad(b.add_object("quad", m), V3f(-1, 0, -1), V3f(1, 0, -1), V3f(1, 0, 1),
           V3f(-1, 0, 1), 3, 3);
  return b.finish();
}

TEST(SurfaceCurvature, ASphereIsOneOverItsRadiusFromOutsideAndMinusThatFromInside) {
  for (float r : {0.01f, 0.5f, 40.0f}) {
    const Scene scene = sphere_and_quad(r);
    const Mesh& sphere = scene.objects[0];
    for (std::uint32_t t = 0; t < sphere.triangle_count(); t += 7) {
      const std::uint32_t* idx = &sphere.indices[3 * t];
      const V3f centre = (sphere.positions[idx[0]] + sphere.positions[idx[1]] +
                          sphere.positions[idx[2]]) /
                         3.0f;
      const V3f outward = (centre - V3f(1, 2, 3)).normalized();
      // A ray toward the centre hits the outside; one from the centre, the inside.
      const SurfacePoint outside = surface_at(scene, 0, t, 1.0f / 3, 1.0f / 3, -outward);
      const SurfacePoint inside = surface_at(scene, 0, t, 1.0f / 3, 1.0f / 3, outward);
      EXPECT_NEAR(surface_curvature(scene, outside), 1.0f / r, 1e-3f / r) << t;
      EXPECT_NEAR(surface_curvature(scene, inside), -1.0f / r, 1e-3f / r) << t;
    }
  }
}

TEST(SurfaceCurvature, AFlatQuadHasNone) {
  const Scene scene = sphere_and_quad(1.0f);
  for (std::uint32_t t = 0; t < scene.objects[1].triangle_count(); ++t) {
    EXPECT_EQ(surface_curvature(scene, surface_at(scene, 1, t, 0.2f, 0.3f, V3f(0, -1, 0))),
              0.0f);
    EXPECT_EQ(surface_curvature(scene, surface_at(scene, 1, t, 0.2f, 0.3f, V3f(0, 1, 0))),
              0.0f);
  }
}

}  // namespace
}  // namespace wt
