// Analytic render tests: radiance, depth and reflections that geometry alone predicts.
#include "engine/scene/builder.hpp"
#include "engine/trace/integrator.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wt {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

Scene plane_under_point_light(float albedo, V3f light, float intensity) {
  SceneBuilder b("plane");
  Material m;
  m.name = "grey";
  m.diffuse = V3f(albedo, albedo, albedo);
  add_quad(b.add_object("plane", b.add_material(m)), V3f(-50, 0, 50), V3f(50, 0, 50),
           V3f(50, 0, -50), V3f(-50, 0, -50), 8, 8);
  b.scene().point_lights.push_back({light, V3f(intensity, intensity, intensity)});
  return b.finish();
}

TEST(AnalyticRender, DiffusePlaneUnderPointLightMatchesIrradiance) {
  const float albedo = 0.6f, intensity = 40.0f;
  const V3f light(0.3f, 2.0f, -0.2f);
  const Scene scene = plane_under_point_light(albedo, light, intensity);
  const Tracer tracer(scene, TraceOptions{});
  Frame f(0, Camera::look_at({0, 3, 3}, {0, 0, 0}, {0, 1, 0}, 50, 64, 48));
  tracer.trace(f);
  int checked = 0;
  for (int y = 0; y < f.height(); y += 3)
    for (int x = 0; x < f.width(); x += 3) {
      ASSERT_TRUE(std::isfinite(f.depth(x, y)));
      const Imath::V3d p = f.camera.unproject(x + 0.5, y + 0.5, f.depth(x, y));
      const V3f d = light - V3f(static_cast<float>(p.x), static_cast<float>(p.y),
                                static_cast<float>(p.z));
      const float d2 = d.length2();
      const float cos_theta = d.y / std::sqrt(d2);
      const float expected = albedo / kPi * intensity * cos_theta / d2;
      EXPECT_NEAR(f.color(x, y).x, expected, 2e-3f * expected)
          << "pixel " << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 300);
}

TEST(AnalyticRender, DepthIsEyeSpaceZOfATiltedPlane) {
  // Plane through (0, 0, 5) with normal n; depth along the view axis, not ray length.
  SceneBuilder b("tilted");
  Material m;
  const auto mat = b.add_material(m);
  const V3f n = V3f(0.3f, 0.2f, -1.0f).normalized();
  V3f t, s;
  t = n.cross(V3f(0, 1, 0)).normalized();
  s = n.cross(t);
  const V3f c(0, 0, 5);
  add_quad(b.add_object("plane", mat), c - t * 20 - s * 20, c + t * 20 - s * 20,
           c + t * 20 + s * 20, c - t * 20 + s * 20);
  const Scene scene = b.finish();
  const Tracer tracer(scene, TraceOptions{});
  Frame f(0, Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60, 41, 31));
  tracer.trace(f);
  for (int y = 0; y < f.height(); ++y)
    for (int x = 0; x < f.width(); ++x) {
      const Imath::V3d dir = f.camera.ray_direction(x + 0.5, y + 0.5);  // camera z = 1
      const Imath::V3d nd(n.x, n.y, n.z);
      const double depth = (nd.dot(Imath::V3d(c.x, c.y, c.z))) / nd.dot(dir);
      EXPECT_NEAR(f.depth(x, y), depth, 1e-5 * depth) << x << "," << y;
    }
}

TEST(AnalyticRender, BackgroundHasInfiniteDepthAndIdZero) {
  SceneBuilder b("small");
  Material m;
  add_quad(b.add_object("quad", b.add_material(m)), V3f(-1, -1, 5), V3f(1, -1, 5),
           V3f(1, 1, 5), V3f(-1, 1, 5));
  const Scene scene = b.finish();
  const Tracer tracer(scene, TraceOptions{});
  Frame f(0, Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 90, 32, 32));
  tracer.trace(f);
  EXPECT_TRUE(std::isinf(f.depth(0, 0)));
  EXPECT_EQ(f.id(0, 0), 0u);
  EXPECT_EQ(f.color(0, 0), V3f(0, 0, 0));
  EXPECT_NEAR(f.depth(16, 16), 5.0f, 1e-5f);
  EXPECT_EQ(f.id(16, 16), 1u);
}

TEST(AnalyticRender, MirrorShowsTheReflectedObjectWhereGeometrySays) {
  // A mirror in the plane x = 0 and a small red emitter at (2, 0, 4); seen from (1, 0, 0)
  // looking toward -x, the emitter appears where its mirror image (-2, 0, 4) projects.
  SceneBuilder b("mirror");
  Material mirror;
  mirror.name = "mirror";
  mirror.kind = MaterialClass::Mirror;
  mirror.diffuse = V3f(0, 0, 0);
  mirror.specular = V3f(0.9f, 0.9f, 0.9f);
  Material red;
  red.name = "red light";
  red.kind = MaterialClass::Emissive;
  red.emission = V3f(1, 0, 0);
  add_quad(b.add_object("mirror", b.add_material(mirror)), V3f(0, -10, -10),
           V3f(0, -10, 10), V3f(0, 10, 10), V3f(0, 10, -10));
  const auto red_m = b.add_material(red);
  const V3f e(2, 0, 4);
  // Facing the mirror (-x): emitters light their front only.
  add_quad(b.add_object("red", red_m), e + V3f(0, -0.2f, -0.2f), e + V3f(0, -0.2f, 0.2f),
           e + V3f(0, 0.2f, 0.2f), e + V3f(0, 0.2f, -0.2f));
  const Scene scene = b.finish();
  TraceOptions opt;
  opt.indirect_rays = 0;
  const Tracer tracer(scene, opt);
  const Camera cam = Camera::look_at({1, 0, 0}, {-1, 0, 1.5}, {0, 1, 0}, 80, 96, 64);
  Frame f(0, cam);
  tracer.trace(f);
  double depth = 0;
  const Imath::V2d image = cam.project({-2, 0, 4}, &depth);
  ASSERT_GT(depth, 0);
  const int x = static_cast<int>(image.x), y = static_cast<int>(image.y);
  ASSERT_TRUE(x >= 0 && y >= 0 && x < 96 && y < 64);
  EXPECT_EQ(f.id(x, y), 1u) << "the pixel sees the mirror";
  EXPECT_NEAR(f.color(x, y).x, 0.9f, 1e-4f)
      << "and in it the red emitter, times the mirror's reflectance";
  EXPECT_NEAR(f.color(x, y).y, 0.0f, 1e-6f);
  // Far from the image of the emitter the mirror reflects only darkness.
  EXPECT_NEAR(f.color(2, 2).x, 0.0f, 1e-6f);
}

TEST(Fresnel, NormalIncidenceAndTotalInternalReflection) {
  // ((n - 1) / (n + 1))^2 = 0.04 for n = 1.5, from either side.
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.0f / 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
  // Inside glass beyond the critical angle asin(1 / 1.5) = 41.8 degrees: all reflected.
  EXPECT_EQ(fresnel_dielectric(std::cos(0.8f), 1.5f), 1.0f);
  EXPECT_LT(fresnel_dielectric(std::cos(0.7f), 1.5f), 1.0f);
  // Grazing incidence from outside reflects everything.
  EXPECT_NEAR(fresnel_dielectric(0.0f, 1.0f / 1.5f), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace wt
