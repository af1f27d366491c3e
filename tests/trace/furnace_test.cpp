// Every bounce of diffuse light (issue 22). The truth: a closed box whose every wall
// emits radiance Le and reflects with albedo rho holds, once light has bounced forever,
// radiance L = Le / (1 - rho) everywhere (the furnace: each wall sees only walls, so
// L = Le + rho L). One bounce alone gives Le (1 + rho), which the test tells apart.
#include "engine/scene/builder.hpp"
#include "engine/trace/indirect_light.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace wt {
namespace {

// A 2 m box whose six walls face in, all of one emitting, reflecting material.
Scene furnace(float albedo, float emission) {
  SceneBuilder b("furnace");
  Material wall;
  wall.name = "glowing wall";
  wall.kind = MaterialClass::Emissive;
  wall.diffuse = V3f(albedo, albedo, albedo);
  wall.emission = V3f(emission, emission, emission);
  Mesh& m = b.add_object("box", b.add_material(wall));
  add_box(m, V3f(-1, -1, -1), V3f(1, 1, 1), 0.25f);
  // add_box faces out: turn every triangle and normal inward.
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    std::swap(m.indices[3 * t + 1], m.indices[3 * t + 2]);
  for (V3f& n : m.normals) n = -n;
  return b.finish();
}

struct FurnaceFrame {
  double mean = 0, lowest = 1e30, highest = 0;
};

// Every pixel of a view from the box's centre toward a wall, an edge and a corner.
FurnaceFrame render(const Scene& scene, int indirect_rays) {
  TraceOptions o;
  o.indirect_rays = indirect_rays;
  o.threads = 2;
  const Tracer tracer(scene, o);
  FurnaceFrame f;
  int count = 0;
  for (const V3f& target : {V3f(0, 0, -1), V3f(1, 0, -1), V3f(1, 1, -1)}) {
    Frame frame(0, Camera::look_at({0, 0, 0}, target, {0, 1, 0}, 60, 24, 24));
    tracer.trace(frame);
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width(); ++x) {
        const double l = frame.color(x, y).x;
        f.mean += l;
        f.lowest = std::min(f.lowest, l);
        f.highest = std::max(f.highest, l);
        ++count;
      }
  }
  f.mean /= count;
  return f;
}

TEST(Furnace, EveryBounceGivesTheClosedForm) {
  for (const float albedo : {0.5f, 0.8f}) {
    const float emission = 1.0f;
    const double truth = emission / (1.0 - albedo);
    const FurnaceFrame f = render(furnace(albedo, emission), 64);
    std::printf("albedo %.1f: closed form %.4f, mean %.4f, range %.4f - %.4f\n", albedo,
                truth, f.mean, f.lowest, f.highest);
    // The mean within 1 % (the figure); every pixel within 2 % (the cache's
    // interpolation and the convergence cut; corners and edges are in view).
    EXPECT_NEAR(f.mean, truth, 0.01 * truth) << "albedo " << albedo;
    EXPECT_GT(f.lowest, 0.98 * truth) << "albedo " << albedo;
    EXPECT_LT(f.highest, 1.02 * truth) << "albedo " << albedo;
  }
}

TEST(Furnace, OneBounceIsNotEnough) {
  // Without the indirect light the walls show Le (1 + rho): the direct light of the
  // other walls, reflected once. The multi-bounce result must be well above it.
  const float albedo = 0.8f;
  const FurnaceFrame direct_only = render(furnace(albedo, 1.0f), 0);
  EXPECT_NEAR(direct_only.mean, 1.0 + albedo, 0.01 * (1.0 + albedo));
}

TEST(Furnace, TheCacheConvergesAndSaysHowManyBounces) {
  const Scene scene = furnace(0.8f, 1.0f);
  TraceOptions o;
  o.threads = 1;
  const Tracer tracer(scene, o);
  const IndirectLight& indirect = tracer.indirect_light();
  std::printf("albedo 0.8: %d bounces, the last changed %.5f of the light\n",
              indirect.bounces(), indirect.last_change());
  // A geometric series of ratio 0.8 falls below 0.1 % of its sum in about 30 terms.
  EXPECT_GT(indirect.bounces(), 20);
  EXPECT_LT(indirect.bounces(), 64);
  EXPECT_LT(indirect.last_change(), 1e-3);
}

TEST(Furnace, TheSameForAnyThreadCount) {
  const Scene scene = furnace(0.6f, 1.0f);
  Frame one(0, Camera::look_at({0, 0, 0}, {1, 0.5f, -1}, {0, 1, 0}, 60, 16, 16));
  Frame two = one;
  TraceOptions o;
  o.threads = 1;
  Tracer(scene, o).trace(one);
  o.threads = 2;
  Tracer(scene, o).trace(two);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_EQ(one.color(x, y), two.color(x, y));
}

}  // namespace
}  // namespace wt
