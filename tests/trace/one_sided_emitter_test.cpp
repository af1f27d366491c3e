// Emitters light only the side their winding makes front (issue 22): a lamp hanging a
// centimetre below a ceiling no longer lights the ceiling behind it. The truth: the
// irradiance under the centre of a uniform square emitter, in closed form.
#include "engine/scene/builder.hpp"
#include "engine/trace/direct_light.hpp"
#include "engine/trace/embree_scene.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wt {
namespace {

// A 1 m square lamp of radiance 10 at height 2 whose front faces down (counter-clockwise
// seen from below), over a floor.
Scene lamp_over_floor(bool two_sided) {
  SceneBuilder b("lamp");
  Material lamp;
  lamp.kind = MaterialClass::Emissive;
  lamp.emission = V3f(10, 10, 10);
  lamp.diffuse = V3f(0.5f, 0.5f, 0.5f);
  lamp.two_sided = two_sided;
  Material floor;
  floor.diffuse = V3f(0.5f, 0.5f, 0.5f);
  add_quad(b.add_object("lamp", b.add_material(lamp)), V3f(-0.5f, 2, -0.5f),
           V3f(0.5f, 2, -0.5f), V3f(0.5f, 2, 0.5f), V3f(-0.5f, 2, 0.5f));
  add_quad(b.add_object("floor", b.add_material(floor)), V3f(-5, 0, 5), V3f(5, 0, 5),
           V3f(5, 0, -5), V3f(-5, 0, -5), 4, 4);
  return b.finish();
}

// Irradiance at distance h under the centre of a square of half-side s and radiance L:
// four corner rectangles, E = 4 L X / sqrt(1 + X^2) atan(X / sqrt(1 + X^2)), X = s / h.
double square_irradiance(double L, double s, double h) {
  const double x = s / h, r = std::sqrt(1 + x * x);
  return 4 * L * x / r * std::atan(x / r);
}

TEST(OneSidedEmitter, LightsItsFrontAsTheClosedFormAndNothingBehind) {
  for (bool two_sided : {false, true}) {
    const Scene scene = lamp_over_floor(two_sided);
    const EmbreeScene embree(scene, 1, nullptr);
    const DirectLight direct(scene, embree.handle(), 256);
    const float below = direct.irradiance(V3f(0, 0.5f, 0), V3f(0, 1, 0)).x;
    const double truth = square_irradiance(10, 0.5, 1.5);
    EXPECT_NEAR(below, truth, 0.02 * truth) << "two-sided " << two_sided;
    // A ceiling 1 cm above the lamp, facing down at it.
    const float behind = direct.irradiance(V3f(0, 2.01f, 0), V3f(0, -1, 0)).x;
    if (two_sided)
      EXPECT_GT(behind, below);  // the back emits too, and 1 cm is nearer than 1.5 m
    else
      EXPECT_EQ(behind, 0.0f);
  }
}

TEST(OneSidedEmitter, ItsBackIsADiffuseSurfaceNotALight) {
  const Scene scene = lamp_over_floor(false);
  TraceOptions o;
  o.indirect_rays = 0;
  const Tracer tracer(scene, o);
  // From above, looking down at the lamp's back; from below, at its front.
  Frame above(0, Camera::look_at({0, 3, 0.01}, {0, 2, 0}, {0, 1, 0}, 20, 8, 8));
  Frame below(0, Camera::look_at({0, 1, 0.01}, {0, 2, 0}, {0, 1, 0}, 20, 8, 8));
  tracer.trace(above);
  tracer.trace(below);
  EXPECT_EQ(above.id(4, 4), 1u);
  EXPECT_EQ(below.id(4, 4), 1u);
  EXPECT_EQ(below.color(4, 4), V3f(10, 10, 10));
  // Nothing lights the back but the bounce from the floor, which is off here.
  EXPECT_LT(above.color(4, 4).x, 0.01f);
}

// The default ceiling lights face down whichever horizontal axis is the longer.
TEST(OneSidedEmitter, TheDefaultLightsFaceTheFloor) {
  for (V3f half : {V3f(5, 1.5f, 1), V3f(1, 1.5f, 5)}) {
    SceneBuilder b("box");
    Material grey;
    add_box(b.add_object("room", b.add_material(grey)), -half, half, 0.5f);
    Scene scene = b.finish();
    add_default_lights(scene);
    const Mesh& lights = scene.objects.back();
    ASSERT_EQ(scene.materials[lights.material].kind, MaterialClass::Emissive);
    for (std::size_t t = 0; t < lights.triangle_count(); ++t) {
      const V3f &a = lights.positions[lights.indices[3 * t]],
                &p1 = lights.positions[lights.indices[3 * t + 1]],
                &p2 = lights.positions[lights.indices[3 * t + 2]];
      EXPECT_LT((p1 - a).cross(p2 - a).y, 0.0f) << "triangle " << t;
    }
    const EmbreeScene embree(scene, 1, nullptr);
    const DirectLight direct(scene, embree.handle(), 64);
    EXPECT_GT(direct.irradiance(V3f(0, -half.y + 0.01f, 0), V3f(0, 1, 0)).x, 1.0f);
  }
}

}  // namespace
}  // namespace wt
