// The coverage antialiasing of edges seen in a mirror (CoverageSampler::visible): a
// bright tilted square on a dark wall behind the camera, seen in a mirror ahead. Every
// rook of a mirror pixel lands on the mirror, so judged by its first hit no pixel inside
// the mirror is a silhouette and the reflected square keeps the one-sample trace's
// stairs; judged by where each specular chain ends, the reflected edges are resolved as
// edges seen directly are. Truth: the tracer's adaptive supersampling (--mode reference).
#include "engine/filter/coverage_antialiasing.hpp"
#include "engine/frame/subpixel_pattern.hpp"
#include "engine/scene/builder.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wt {
namespace {

constexpr int kW = 96, kH = 72;

Scene mirror_room() {
  SceneBuilder b("mirror room");
  Material mirror;
  mirror.kind = MaterialClass::Mirror;
  mirror.diffuse = {0.02f, 0.02f, 0.02f};
  mirror.specular = {0.92f, 0.92f, 0.92f};
  Material wall;
  wall.diffuse = {0.1f, 0.1f, 0.1f};
  Material lamp;
  lamp.kind = MaterialClass::Emissive;
  lamp.two_sided = true;
  lamp.emission = {4.0f, 4.0f, 4.0f};
  add_quad(b.add_object("mirror", b.add_material(mirror)), {-3, -2, 4}, {3, -2, 4},
           {3, 2, 4}, {-3, 2, 4});
  add_quad(b.add_object("wall", b.add_material(wall)), {-12, -12, -6}, {-12, 12, -6},
           {12, 12, -6}, {12, -12, -6}, 4, 4);
  // A square of 1.4 m turned by 0.2 rad in the wall's plane, 10 cm in front of it.
  const float c = std::cos(0.2f) * 0.7f, s = std::sin(0.2f) * 0.7f;
  const V3f o(0.3f, 0.2f, -5.9f);
  add_quad(b.add_object("square", b.add_material(lamp)), o + V3f(-c + s, -s - c, 0),
           o + V3f(c + s, s - c, 0), o + V3f(c - s, s + c, 0),
           o + V3f(-c - s, -s + c, 0));
  return b.finish();
}

CoverageSampler sampler_of(const Tracer& t, bool chains) {
  CoverageSampler c;
  c.intersect = [&t](const Camera& cam, std::span<const V2d> p, std::span<PrimaryHit> h) {
    t.intersect(cam, p, h);
  };
  c.shade = [&t](const Camera& cam, std::span<const V2d> p, float spacing,
                 std::span<V3f> out) { t.shade(cam, p, spacing, out); };
  if (chains)
    c.visible = [&t](const Camera& cam, std::span<const V2d> p, std::span<PrimaryHit> h) {
      t.visible_surfaces(cam, p, h);
    };
  c.offsets = reference_subpixel_pattern().offsets;
  return c;
}

float error(const V3f& a, const V3f& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

class MirrorAntialiasing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(mirror_room());
    TraceOptions t;
    t.indirect_rays = 0;
    tracer_ = new Tracer(*scene_, t);
  }
  static void TearDownTestSuite() {
    delete tracer_;
    delete scene_;
  }
  static Scene* scene_;
  static Tracer* tracer_;
};
Scene* MirrorAntialiasing::scene_ = nullptr;
Tracer* MirrorAntialiasing::tracer_ = nullptr;

TEST_F(MirrorAntialiasing, ChainEndsFollowTheMirrorToTheWallAndTheSquare) {
  const Camera cam = Camera::look_at({0, 0, 0}, {0, 0, 4}, {0, 1, 0}, 60.0, kW, kH);
  // The image centre: the mirror (object 1) directly; through it, 4 m there and about
  // 10 m back, the wall (2) or the square (3), one bounce.
  const V2d centre(kW / 2.0 + 0.5, kH / 2.0 + 0.5);
  PrimaryHit direct, seen;
  tracer_->intersect(cam, std::span(&centre, 1), std::span(&direct, 1));
  tracer_->visible_surfaces(cam, std::span(&centre, 1), std::span(&seen, 1));
  EXPECT_EQ(direct.id, 1u);
  EXPECT_EQ(direct.bounces, 0);
  EXPECT_TRUE(seen.id == 2u || seen.id == 3u) << seen.id;
  EXPECT_EQ(seen.bounces, 1);
  EXPECT_NEAR(seen.depth, 4.0f + 9.9f, 0.2f);
  // A wall point seen directly is its own hit.
  const Camera back = Camera::look_at({0, 0, 0}, {0, 0, -6}, {0, 1, 0}, 60.0, kW, kH);
  tracer_->visible_surfaces(back, std::span(&centre, 1), std::span(&seen, 1));
  tracer_->intersect(back, std::span(&centre, 1), std::span(&direct, 1));
  EXPECT_EQ(seen.id, direct.id);
  EXPECT_EQ(seen.depth, direct.depth);
  EXPECT_EQ(seen.bounces, 0);
}

TEST_F(MirrorAntialiasing, ReflectedEdgesApproachTheReference) {
  const Camera cam =
      Camera::look_at({0.013, 0.021, 0}, {0.013, 0.021, 4}, {0, 1, 0}, 60.0, kW, kH);
  Frame frame(0, cam), reference(0, cam);
  tracer_->trace(frame);
  tracer_->trace_reference(reference);
  Plane<V3f> first_hits, chains;
  CoverageStats stats_first, stats_chains;
  coverage_antialias(frame, sampler_of(*tracer_, false), CoverageOptions{}, first_hits,
                     &stats_first);
  coverage_antialias(frame, sampler_of(*tracer_, true), CoverageOptions{}, chains,
                     &stats_chains);
  double one_sample = 0, by_first_hit = 0, by_chain = 0;
  int mirror_pixels = 0;
  for (std::size_t i = 0; i < frame.color.size(); ++i) {
    if (static_cast<MaterialClass>(frame.material[i]) != MaterialClass::Mirror) continue;
    ++mirror_pixels;
    one_sample += error(frame.color[i], reference.color[i]);
    by_first_hit += error(first_hits[i], reference.color[i]);
    by_chain += error(chains[i], reference.color[i]);
  }
  std::printf(
      "  %d mirror pixels; summed error against the reference: one sample %.3f, "
      "first hits %.3f, chain ends %.3f; resolved %zu / %zu pixels\n",
      mirror_pixels, one_sample, by_first_hit, by_chain, stats_first.silhouette_pixels,
      stats_chains.silhouette_pixels);
  ASSERT_GT(mirror_pixels, kW * kH / 2);  // the mirror fills most of the view
  EXPECT_GT(one_sample, 1.0);             // the reflected square's stairs
  // By their first hits only the mirror's own outline is resolved.
  EXPECT_GT(by_first_hit, 0.95 * one_sample);
  EXPECT_LT(by_chain, 0.4 * one_sample);
  EXPECT_GT(stats_chains.silhouette_pixels, stats_first.silhouette_pixels);
}

TEST_F(MirrorAntialiasing, WithoutMirrorsInViewTheChainsChangeNothing) {
  // The wall and the square seen directly: every hit is its own chain's end.
  const Camera cam =
      Camera::look_at({0.013, 0.021, 0}, {0.013, 0.021, -6}, {0, 1, 0}, 60.0, kW, kH);
  Frame frame(0, cam);
  tracer_->trace(frame);
  Plane<V3f> a, b;
  CoverageStats sa, sb;
  coverage_antialias(frame, sampler_of(*tracer_, false), CoverageOptions{}, a, &sa);
  coverage_antialias(frame, sampler_of(*tracer_, true), CoverageOptions{}, b, &sb);
  ASSERT_GT(sa.silhouette_pixels, 0u);  // the square's outline
  EXPECT_EQ(sa.silhouette_pixels, sb.silhouette_pixels);
  EXPECT_EQ(sa.rays, sb.rays);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

}  // namespace
}  // namespace wt
