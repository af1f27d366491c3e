// The keyframes' shading at the diffuse hits of re-traced rays (engine/warp/
// keyframe_shading.hpp): keyframes of a wall whose pixels hold known values, looked up at
// points on it, off it, behind it, outside the view and from its other side; and the
// derived frames of the atrium, whose mirror and glass pixels take their diffuse hits'
// shading from the keyframes, against the same frames shaded hit by hit.
#include "engine/warp/keyframe_shading.hpp"

#include "engine/scene/builtin_scenes.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/keyframe_reflections.hpp"
#include "engine/warp/middle_frame_records.hpp"
#include "tests/warp/atrium_keyframes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

namespace wt {
namespace {

constexpr int kW = 33, kH = 21;  // odd sizes
constexpr float kWallDepth = 5.0f;

// A keyframe looking down +z at a wall (object `id`) at z = 5 whose pixel (x, y) holds
// colour (x, y, tag) and the shading plane (x, y, -tag); its normal faces the camera.
Frame wall_keyframe(int index, float tag, std::uint32_t id = 1) {
  const Camera cam = Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, -1, 0}, 50.0, kW, kH);
  Frame f(index, cam);
  f.shading = Plane<V3f>(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      f.color(x, y) = V3f(static_cast<float>(x), static_cast<float>(y), tag);
      f.shading(x, y) = V3f(static_cast<float>(x), static_cast<float>(y), -tag);
      f.depth(x, y) = kWallDepth;
      f.id(x, y) = id;
      f.material(x, y) = static_cast<std::uint8_t>(MaterialClass::Diffuse);
      f.normal(x, y) = V3f(0, 0, -1);
    }
  return f;
}

V3f on_wall(const Frame& key, double u, double v) {
  const Imath::V3d p = key.camera.unproject(u, v, kWallDepth);
  return V3f(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
}

const V3f kFacing(0, 0, -1);

// The atrium's tracer at 16 light samples everywhere (only the lookups differ between
// the derived frames compared), and derive options that re-trace every view-dependent
// object.
Tracer atrium_tracer(const Scene& scene) {
  TraceOptions topt;
  topt.light_samples = 16;
  topt.secondary_light_samples = 16;
  topt.indirect_rays = 16;
  return Tracer(scene, topt);
}

using testing::atrium_keyframes;
using testing::KeyframePair;

DeriveOptions retracing_view_dependent(const Scene& scene) {
  DeriveOptions o;
  for (std::uint32_t id = 1; id <= scene.objects.size(); ++id)
    if (is_view_dependent(scene.materials[scene.objects[id - 1].material].kind))
      o.retrace_objects.push_back(id);
  return o;
}

TEST(KeyframeShading, APointAtAPixelCentreGivesThatPixelAndBetweenThemTheBilinearMix) {
  const Frame a = wall_keyframe(0, 1.0f);
  const KeyframeShading lookup(a, a, 0.0, WarpOptions{});
  V3f s;
  bool times_albedo = true;
  ASSERT_TRUE(lookup.lookup(1, on_wall(a, 7.5, 4.5), kFacing, 0.0f, s, times_albedo));
  EXPECT_FALSE(times_albedo);  // no re-textured object: the colour itself
  EXPECT_NEAR(s.x, 7.0f, 1e-3f);
  EXPECT_NEAR(s.y, 4.0f, 1e-3f);
  EXPECT_FLOAT_EQ(s.z, 1.0f);
  ASSERT_TRUE(lookup.lookup(1, on_wall(a, 10.25, 12.75), kFacing, 0.0f, s, times_albedo));
  EXPECT_NEAR(s.x, 9.75f, 1e-3f);
  EXPECT_NEAR(s.y, 12.25f, 1e-3f);
  // The image's last pixel centres and a quarter pixel past them: the pixels inside.
  ASSERT_TRUE(
      lookup.lookup(1, on_wall(a, kW - 0.25, kH - 0.25), kFacing, 0.0f, s, times_albedo));
  EXPECT_NEAR(s.x, kW - 1.0f, 1e-3f);
  EXPECT_NEAR(s.y, kH - 1.0f, 1e-3f);
  EXPECT_EQ(lookup.asked(), 3u);
  EXPECT_EQ(lookup.found(), 3u);
}

TEST(KeyframeShading, PointsNoKeyframeSawAreShadedInstead) {
  const Frame a = wall_keyframe(0, 1.0f);
  const KeyframeShading lookup(a, a, 0.0, WarpOptions{});
  V3f s(-7, -7, -7);
  bool times_albedo = false;
  const V3f p = on_wall(a, 12.5, 8.5);
  // Another object there.
  EXPECT_FALSE(lookup.lookup(2, p, kFacing, 0.0f, s, times_albedo));
  // The wall's other side (a thin wall seen from behind).
  EXPECT_FALSE(lookup.lookup(1, p, -kFacing, 0.0f, s, times_albedo));
  // A point behind the wall (hidden) and one in front of it (the wall is not there).
  EXPECT_FALSE(lookup.lookup(1, p * 1.2f, kFacing, 0.0f, s, times_albedo));
  EXPECT_FALSE(lookup.lookup(1, p * 0.8f, kFacing, 0.0f, s, times_albedo));
  // Behind the camera, outside the view, at infinity, not a number.
  EXPECT_FALSE(lookup.lookup(1, -p, kFacing, 0.0f, s, times_albedo));
  EXPECT_FALSE(lookup.lookup(1, on_wall(a, -3.0, 8.5), kFacing, 0.0f, s, times_albedo));
  EXPECT_FALSE(
      lookup.lookup(1, on_wall(a, 12.5, kH + 2.0), kFacing, 0.0f, s, times_albedo));
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(lookup.lookup(1, V3f(0, 0, inf), kFacing, 0.0f, s, times_albedo));
  EXPECT_FALSE(lookup.lookup(1, V3f(1e30f, 0, 1), kFacing, 0.0f, s, times_albedo));
  EXPECT_FALSE(lookup.lookup(1, V3f(nan, 0, 5), kFacing, 0.0f, s, times_albedo));
  EXPECT_FALSE(lookup.lookup(1, p, V3f(nan, nan, nan), 0.0f, s, times_albedo));
  EXPECT_EQ(s, V3f(-7, -7, -7));  // untouched
  EXPECT_EQ(lookup.found(), 0u);
}

TEST(KeyframeShading,
     ATracedPixelsPointTakesTheKeyframesPixelsThenTheMiddleFramesRecords) {
  const Frame a = wall_keyframe(0, 1.0f), b = wall_keyframe(10, 3.0f);
  // The middle frame's records: two points on the wall left of the keyframes' view (a
  // lookup takes at least two records).
  const V3f off_view = on_wall(a, -4.5, 8.5);
  const V3f shading(0.25f, 0.5f, 0.75f);
  const KeyframeReflections middle(
      SecondaryHits{SecondaryHit(off_view, kFacing, 1, 0.2f, shading),
                    SecondaryHit(on_wall(a, -4.0, 8.5), kFacing, 1, 0.2f, shading)});
  KeyframeShadingOptions only_middle;
  only_middle.primary_from_keyframes = false;
  const KeyframeShading lookup(a, b, 0.25, WarpOptions{}, {}, &middle);
  const KeyframeShading without(a, b, 0.25, WarpOptions{}, only_middle, &middle);
  V3f s;
  bool times_albedo = true;
  // Seen by both keyframes: their colours weighed by the time (3/4 a, 1/4 b), no albedo.
  ASSERT_TRUE(lookup.primary(1, on_wall(a, 7.5, 4.5), kFacing, 0.2f, s, times_albedo));
  EXPECT_FALSE(times_albedo);
  EXPECT_NEAR(s.x, 7.0f, 1e-3f);
  EXPECT_NEAR(s.y, 4.0f, 1e-3f);
  EXPECT_NEAR(s.z, 0.75f * 1.0f + 0.25f * 3.0f, 1e-4f);
  // Outside both keyframes' views: the middle frame's record, over the albedo.
  ASSERT_TRUE(lookup.primary(1, off_view, kFacing, 0.2f, s, times_albedo));
  EXPECT_TRUE(times_albedo);
  EXPECT_NEAR(s.y, 0.5f, 1e-3f);
  // Neither: another object, the wall's other side, a point behind it.
  EXPECT_FALSE(lookup.primary(2, on_wall(a, 7.5, 4.5), kFacing, 0.2f, s, times_albedo));
  EXPECT_FALSE(lookup.primary(1, on_wall(a, 7.5, 4.5), -kFacing, 0.2f, s, times_albedo));
  EXPECT_FALSE(
      lookup.primary(1, on_wall(a, 7.5, 4.5) * 1.2f, kFacing, 0.2f, s, times_albedo));
  EXPECT_EQ(lookup.primary_asked(), 5u);
  EXPECT_EQ(lookup.primary_from_keyframes(), 1u);
  EXPECT_EQ(lookup.primary_found(), 1u);
  // Without the keyframes' pixels only the record serves.
  EXPECT_FALSE(without.primary(1, on_wall(a, 7.5, 4.5), kFacing, 0.2f, s, times_albedo));
  EXPECT_TRUE(without.primary(1, off_view, kFacing, 0.2f, s, times_albedo));
  EXPECT_EQ(without.primary_from_keyframes(), 0u);
}

TEST(KeyframeShading, OnlyTheCornersOnThePointsSurfaceCount) {
  Frame a = wall_keyframe(0, 1.0f);
  // Between centres (7.5, 4.5) .. (8.5, 5.5): the right column shows another object, the
  // lower left pixel the background.
  a.id(8, 4) = a.id(8, 5) = 2;
  a.depth(7, 5) = std::numeric_limits<float>::infinity();
  a.id(7, 5) = 0;
  const KeyframeShading lookup(a, a, 0.0, WarpOptions{});
  V3f s;
  bool times_albedo = false;
  ASSERT_TRUE(lookup.lookup(1, on_wall(a, 8.2, 5.1), kFacing, 0.0f, s, times_albedo));
  EXPECT_NEAR(s.x, 7.0f, 1e-3f);  // (7, 4) alone
  EXPECT_NEAR(s.y, 4.0f, 1e-3f);
}

TEST(KeyframeShading, TwoKeyframesAreWeighedByTheFramesTime) {
  const Frame a = wall_keyframe(0, 1.0f), b = wall_keyframe(8, 3.0f);
  V3f s;
  bool times_albedo = false;
  const KeyframeShading quarter(a, b, 0.25, WarpOptions{});
  ASSERT_TRUE(quarter.lookup(1, on_wall(a, 5.5, 5.5), kFacing, 0.0f, s, times_albedo));
  EXPECT_NEAR(s.z, 0.75f * 1.0f + 0.25f * 3.0f, 1e-5f);
  // Where only one keyframe sees the point, that one's value whatever the time.
  Frame hidden_in_b = b;
  hidden_in_b.id(5, 5) = 2;
  const KeyframeShading one(a, hidden_in_b, 0.9, WarpOptions{});
  ASSERT_TRUE(one.lookup(1, on_wall(a, 5.5, 5.5), kFacing, 0.0f, s, times_albedo));
  EXPECT_NEAR(s.z, 1.0f, 1e-6f);
  // A time that is not a number weighs both alike.
  const KeyframeShading odd(a, b, std::numeric_limits<double>::quiet_NaN(),
                            WarpOptions{});
  ASSERT_TRUE(odd.lookup(1, on_wall(a, 5.5, 5.5), kFacing, 0.0f, s, times_albedo));
  EXPECT_NEAR(s.z, 2.0f, 1e-5f);
}

TEST(KeyframeShading, AReTexturedSurfaceGivesItsShadingOverTheAlbedo) {
  Scene scene;
  Material tiles;
  tiles.pattern = Pattern::Tiles;
  scene.materials.push_back(tiles);
  scene.objects.emplace_back();
  scene.objects.back().material = 0;
  WarpOptions options;
  options.textures = &scene;
  const Frame a = wall_keyframe(0, 2.0f);
  V3f s;
  bool times_albedo = false;
  const KeyframeShading lookup(a, a, 0.0, options);
  ASSERT_TRUE(lookup.lookup(1, on_wall(a, 3.5, 2.5), kFacing, 0.0f, s, times_albedo));
  EXPECT_TRUE(times_albedo);
  EXPECT_FLOAT_EQ(s.z, -2.0f);  // from the shading plane, not the colour
  // A keyframe without its shading plane cannot serve it.
  Frame bare = a;
  bare.shading = Plane<V3f>();
  const KeyframeShading without(bare, bare, 0.0, options);
  EXPECT_FALSE(without.lookup(1, on_wall(a, 3.5, 2.5), kFacing, 0.0f, s, times_albedo));
}

// The atrium's mirror and glass pixels between two keyframes, derived with the keyframes'
// shading and with every hit shaded: the same frame but for the diffuse hits, which
// agree within a small error; and a large share of the hits came from the keyframes.
TEST(KeyframeShading, DerivedMirrorAndGlassPixelsMatchTheShadedOnes) {
  const Scene scene = make_atrium();
  const Tracer tracer = atrium_tracer(scene);
  const auto [a, b] = atrium_keyframes(tracer, 40, 48);
  const Camera cam = atrium_path().pose(44).camera(160, 120);
  Frame full(44, cam);
  tracer.trace(full);
  const DeriveOptions with = retracing_view_dependent(scene);
  DeriveOptions without = with;
  without.keyframe_shading = false;
  DeriveStats s_with, s_without;
  const Frame f_with = derive_frame(44, cam, a, b, tracer, with, &s_with);
  const Frame f_without = derive_frame(44, cam, a, b, tracer, without, &s_without);
  EXPECT_EQ(s_without.secondary_hits, 0u);
  ASSERT_GT(s_with.secondary_hits, 1000u);
  const double found = static_cast<double>(s_with.secondary_hits_from_keyframes) /
                       static_cast<double>(s_with.secondary_hits);
  std::printf("diffuse hits %llu, from the keyframes %.1f %%\n",
              static_cast<unsigned long long>(s_with.secondary_hits), 100.0 * found);
  EXPECT_GT(found, 0.1);
  EXPECT_EQ(
      std::memcmp(f_with.traced.data(), f_without.traced.data(), f_with.traced.bytes()),
      0);
  // Mirror and glass pixels: the mean relative difference of the two small, and no
  // larger than the shaded frame's own difference from the trace of the frame.
  double diff = 0, shaded_vs_trace = 0, sum = 0;
  std::size_t n = 0, changed = 0;
  for (std::size_t i = 0; i < f_with.color.size(); ++i) {
    if (!f_with.traced[i] ||
        !is_view_dependent(static_cast<MaterialClass>(f_with.material[i])))
      continue;
    const V3f d = f_with.color[i] - f_without.color[i];
    const V3f e = f_without.color[i] - full.color[i];
    diff += std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
    shaded_vs_trace += std::abs(e.x) + std::abs(e.y) + std::abs(e.z);
    sum += f_without.color[i].x + f_without.color[i].y + f_without.color[i].z;
    changed += d != V3f(0, 0, 0);
    ++n;
  }
  ASSERT_GT(n, 500u);
  std::printf("%zu mirror and glass pixels, %zu changed, mean relative difference %.4f\n",
              n, changed, diff / sum);
  EXPECT_GT(changed, n / 10);  // the lookups did something
  EXPECT_LT(diff / sum, 0.01);
  // Shaded this way or that, the pixels are those of the trace (identical masks, the
  // same rays): the shaded frame equals it exactly, the looked-up one nearly.
  EXPECT_EQ(shaded_vs_trace, 0.0);
}

// The same frame with the keyframes' reflections kept (Frame::reflections, as the
// keyframe stage traces them): most of the diffuse hits the keyframes' pixels do not show
// (what the mirror shows behind the camera) and the mirror's and glass's faint diffuse
// parts come from them, and the frame stays close to the one shaded hit by hit.
TEST(KeyframeShading, TheKeyframesReflectionsServeMostOfTheRestAlike) {
  const Scene scene = make_atrium();
  const Tracer tracer = atrium_tracer(scene);
  SecondaryHits hits_a, hits_b;
  auto [a, b] = atrium_keyframes(tracer, 100, 108, &hits_a, &hits_b);
  const Camera cam = atrium_path().pose(104).camera(160, 120);
  const DeriveOptions pixels = retracing_view_dependent(scene);
  DeriveOptions shaded = pixels;
  shaded.keyframe_shading = false;
  DeriveStats s_pixels, s_reflections;
  const Frame f_shaded = derive_frame(104, cam, a, b, tracer, shaded);
  const Frame f_pixels = derive_frame(104, cam, a, b, tracer, pixels, &s_pixels);
  a.reflections = std::make_shared<const KeyframeReflections>(std::move(hits_a));
  b.reflections = std::make_shared<const KeyframeReflections>(std::move(hits_b));
  const Frame f_reflections =
      derive_frame(104, cam, a, b, tracer, pixels, &s_reflections);
  ASSERT_GT(s_reflections.secondary_hits, 300u);
  const auto share = [](const DeriveStats& s, std::uint64_t n) {
    return static_cast<double>(n) / static_cast<double>(s.secondary_hits);
  };
  std::printf(
      "diffuse hits %llu: from the keyframes' pixels %.1f %%, with their "
      "reflections %.1f %% (%.1f %% from those)\n",
      static_cast<unsigned long long>(s_reflections.secondary_hits),
      100.0 * share(s_pixels, s_pixels.secondary_hits_from_keyframes),
      100.0 * share(s_reflections, s_reflections.secondary_hits_from_keyframes),
      100.0 * share(s_reflections, s_reflections.secondary_hits_from_reflections));
  // (At 640x480 the share is 91 %: the records' footprints are smaller there than the
  // light's detail more often.)
  EXPECT_LT(share(s_pixels, s_pixels.secondary_hits_from_keyframes), 0.1);
  EXPECT_GT(share(s_reflections, s_reflections.secondary_hits_from_keyframes), 0.5);
  // Against the frame shaded hit by hit, on the mirror and glass pixels: the reflections'
  // frame within a small mean relative difference, and no pixel far off.
  double diff = 0, sum = 0, worst = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < f_shaded.color.size(); ++i) {
    if (!f_shaded.traced[i] ||
        !is_view_dependent(static_cast<MaterialClass>(f_shaded.material[i])))
      continue;
    const V3f d = f_reflections.color[i] - f_shaded.color[i];
    const float e = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
    const float c = f_shaded.color[i].x + f_shaded.color[i].y + f_shaded.color[i].z;
    diff += e;
    sum += c;
    worst = std::max(worst, static_cast<double>(e / std::max(c, 0.05f)));
    ++n;
  }
  ASSERT_GT(n, 300u);
  std::printf("%zu mirror and glass pixels: mean relative difference %.4f, worst %.3f\n",
              n, diff / sum, worst);
  EXPECT_LT(diff / sum, 0.01);
  EXPECT_LT(worst, 0.25);
}

// The atrium's segment 50-75 (the mirror turns past what the keyframes' mirror rays saw)
// at 160x120: the middle frame 62 derived first with its mirrors and glass re-traced
// keeps the diffuse hits its rays shaded (DeriveOptions::secondary_hits), and frames 56
// and 68 derived with them take a larger share of their hits from records, with the same
// pixels traced, every other pixel and the G-buffer bit for bit the same, and the mirror
// and glass pixels close to the frames derived without them.
TEST(KeyframeShading, TheMiddleFramesMirrorAndGlassHitsServeTheSegmentsOtherFrames) {
  const Scene scene = make_atrium();
  const Tracer tracer = atrium_tracer(scene);
  SecondaryHits hits_a, hits_b;
  auto [a, b] = atrium_keyframes(tracer, 50, 75, &hits_a, &hits_b);
  a.reflections = std::make_shared<const KeyframeReflections>(std::move(hits_a));
  b.reflections = std::make_shared<const KeyframeReflections>(std::move(hits_b));
  const CameraPath path = atrium_path();
  DeriveOptions ahead = retracing_view_dependent(scene);
  SecondaryHits hits_m;
  ahead.secondary_hits = &hits_m;
  ahead.max_secondary_hits = middle_frame_reflection_cap(160, 120);
  DeriveStats sm;
  const Frame middle =
      derive_frame(62, path.pose(62).camera(160, 120), a, b, tracer, ahead, &sm);
  // What the middle frame kept: hits its keyframes did not hold, at most the cap.
  ASSERT_GT(hits_m.size(), 200u);
  EXPECT_LE(hits_m.size(), ahead.max_secondary_hits);
  EXPECT_LE(hits_m.size(), sm.secondary_hits - sm.secondary_hits_from_keyframes);
  const KeyframeReflections kept(std::move(hits_m));
  for (const int f : {56, 68}) {
    const Camera cam = path.pose(f).camera(160, 120);
    const DeriveOptions without = retracing_view_dependent(scene);
    DeriveOptions with = without;
    with.middle_reflections = &kept;
    DeriveStats s0, s1;
    const Frame f0 = derive_frame(f, cam, a, b, tracer, without, &s0);
    const Frame f1 = derive_frame(f, cam, a, b, tracer, with, &s1);
    ASSERT_EQ(s0.secondary_hits, s1.secondary_hits);
    ASSERT_GT(s0.secondary_hits, 1000u);
    const auto share = [](std::uint64_t n, std::uint64_t of) {
      return static_cast<double>(n) / static_cast<double>(of);
    };
    const double before = share(s0.secondary_hits_from_keyframes, s0.secondary_hits);
    const double after = share(s1.secondary_hits_from_keyframes, s1.secondary_hits);
    EXPECT_EQ(s0.secondary_hits_from_middle, 0u);
    EXPECT_GT(s1.secondary_hits_from_middle, 0u);
    EXPECT_EQ(s1.secondary_hits_from_keyframes - s0.secondary_hits_from_keyframes,
              s1.secondary_hits_from_middle);
    EXPECT_EQ(std::memcmp(f0.traced.data(), f1.traced.data(), f0.traced.bytes()), 0);
    EXPECT_EQ(std::memcmp(f0.depth.data(), f1.depth.data(), f0.depth.bytes()), 0);
    EXPECT_EQ(std::memcmp(f0.id.data(), f1.id.data(), f0.id.bytes()), 0);
    double diff = 0, sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < f0.color.size(); ++i) {
      if (!f0.traced[i]) {
        ASSERT_EQ(f0.color[i], f1.color[i]);
        continue;
      }
      const V3f d = f1.color[i] - f0.color[i];
      diff += std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
      sum += f0.color[i].x + f0.color[i].y + f0.color[i].z;
      ++n;
    }
    std::printf(
        "  frame %d: %llu diffuse hits, %.1f %% from records without the middle frame's, "
        "%.1f %% with them; traced pixels' mean relative difference %.4f\n",
        f, static_cast<unsigned long long>(s0.secondary_hits), 100.0 * before,
        100.0 * after, diff / sum);
    EXPECT_GT(after, before + 0.05);
    ASSERT_GT(n, 500u);
    EXPECT_LT(diff / sum, 0.01);
  }
}

}  // namespace
}  // namespace wt
