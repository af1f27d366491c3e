// The tracer gives bit-identical pixels whatever the thread count, and the masked entry
// point traces exactly the masked pixels, as the full trace would.
#include "engine/scene/builtin_scenes.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace wt {
namespace {

bool same_bits(const Frame& a, const Frame& b) {
  return std::memcmp(a.color.data(), b.color.data(), a.color.bytes()) == 0 &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.bytes()) == 0 &&
         std::memcmp(a.id.data(), b.id.data(), a.id.bytes()) == 0 &&
         std::memcmp(a.normal.data(), b.normal.data(), a.normal.bytes()) == 0;
}

class AtriumTrace : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(make_atrium()); }
  static void TearDownTestSuite() { delete scene_; }
  static Camera camera(int frame) { return atrium_path().pose(frame).camera(80, 60); }
  static Scene* scene_;
};
Scene* AtriumTrace::scene_ = nullptr;

TEST_F(AtriumTrace, OneAndTwoThreadsGiveIdenticalFrames) {
  TraceOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Tracer t1(*scene_, one), t2(*scene_, two);
  for (int frame : {0, 120}) {
    Frame a(frame, camera(frame)), b(frame, camera(frame));
    t1.trace(a);
    t2.trace(b);
    EXPECT_TRUE(same_bits(a, b)) << "trace, frame " << frame;
  }
  Frame a(60, camera(60)), b(60, camera(60));
  t1.trace_reference(a);
  t2.trace_reference(b);
  EXPECT_TRUE(same_bits(a, b)) << "reference";
}

TEST_F(AtriumTrace, MaskedTraceTouchesOnlyTheMaskAndMatchesTheFullTrace) {
  const Tracer tracer(*scene_, TraceOptions{});
  Frame full(30, camera(30)), masked(30, camera(30));
  tracer.trace(full);
  Plane<std::uint8_t> mask(80, 60, 0);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) mask(x, y) = ((x * 7 + y * 3) % 5 == 0) ? 1 : 0;
  const TraceStats stats = tracer.trace_masked(masked, mask);
  std::uint64_t count = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      if (mask(x, y)) {
        ++count;
        EXPECT_EQ(masked.color(x, y), full.color(x, y));
        EXPECT_EQ(masked.depth(x, y), full.depth(x, y));
        EXPECT_EQ(masked.id(x, y), full.id(x, y));
        EXPECT_EQ(masked.traced(x, y), 1);
      } else {
        EXPECT_EQ(masked.traced(x, y), 0);
        EXPECT_EQ(masked.color(x, y), V3f(0, 0, 0));
      }
    }
  EXPECT_EQ(stats.pixels, count);
  EXPECT_EQ(stats.primary_rays, count);
}

TEST_F(AtriumTrace, ReferenceSupersamplesWhereOneSampleAliases) {
  // Silhouettes (a pixel whose neighbour shows another object): the reference averages
  // many samples there, so it differs from the single centre sample, while inside the
  // prefiltered tiled floor the two agree closely.
  const Tracer tracer(*scene_, TraceOptions{});
  Frame one(0, camera(0)), ref(0, camera(0));
  tracer.trace(one);
  const TraceStats stats = tracer.trace_reference(ref);
  EXPECT_GT(stats.primary_rays, 5ull * 80 * 60)
      << "more than the first pass of 4 + centre per pixel";
  EXPECT_LT(stats.primary_rays, 17ull * 80 * 60);
  double edge_diff = 0, floor_diff = 0;
  int edge_pixels = 0, floor_pixels = 0;
  for (int y = 1; y < 59; ++y)
    for (int x = 1; x < 79; ++x) {
      const std::uint32_t id = one.id(x, y);
      const bool edge = one.id(x - 1, y) != id || one.id(x + 1, y) != id ||
                        one.id(x, y - 1) != id || one.id(x, y + 1) != id;
      const double d = std::abs(ref.color(x, y).x - one.color(x, y).x);
      if (edge) {
        edge_diff += d;
        ++edge_pixels;
      } else if (id == 1) {  // the floor is the first object
        floor_diff += d;
        ++floor_pixels;
      }
    }
  ASSERT_GT(edge_pixels, 100);
  ASSERT_GT(floor_pixels, 100);
  EXPECT_GT(edge_diff / edge_pixels, 0.02);
  EXPECT_GT(edge_diff / edge_pixels, 3 * floor_diff / floor_pixels);
}

TEST_F(AtriumTrace, SceneHasWhatTheMethodNeeds) {
  EXPECT_GE(scene_->triangle_count(), 20000u);
  bool mirror = false, glass = false, glossy = false, emitter = false;
  for (const Mesh& m : scene_->objects) {
    const MaterialClass k = scene_->materials[m.material].kind;
    mirror |= k == MaterialClass::Mirror;
    glass |= k == MaterialClass::Glass;
    glossy |= k == MaterialClass::Glossy;
    emitter |= k == MaterialClass::Emissive;
  }
  EXPECT_TRUE(mirror && glass && glossy && emitter);
  EXPECT_EQ(atrium_path().frame_count(), 200);
  EXPECT_EQ(atrium_path().fps(), 30.0);
}

}  // namespace
}  // namespace wt
