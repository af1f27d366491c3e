// The warp's re-texturing (WarpOptions::textures): a diffuse surface's procedural pattern
// is evaluated at each destination pixel over that pixel's footprint, and only the
// shading is carried from the keyframe. Checked against a trace of the destination
// camera, against the plain warp, at the identity, without patterns, and with black
// tiles.
#include "engine/filter/filter_quality.hpp"
#include "engine/scene/builder.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/forward_warp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace wt {
namespace {

Material tiles(V3f dark = V3f(0.1f, 0.09f, 0.09f)) {
  Material m;
  m.name = "tiles";
  m.diffuse = V3f(0.78f, 0.76f, 0.72f);
  m.pattern = Pattern::Tiles;
  m.pattern_period = 0.06f;  // the atrium's
  m.pattern_color = dark;
  return m;
}

// A tiled floor lit from above (nothing casts a shadow on it: what is left of a warp's
// error is then the pattern's, not a hard shadow's edge).
Scene floor_scene(const Material& floor) {
  SceneBuilder b("tiled floor");
  add_quad(b.add_object("floor", b.add_material(floor)), V3f(-50, 0, 50), V3f(50, 0, 50),
           V3f(50, 0, -50), V3f(-50, 0, -50), 8, 8);
  b.scene().point_lights.push_back({V3f(1, 6, -2), V3f(300, 300, 300)});
  return b.finish();
}

TraceOptions options() {
  TraceOptions o;
  o.threads = 2;
  o.indirect_rays = 0;
  return o;
}

// 1.6 m above the floor looking 20 degrees down: the tiles go from several pixels a
// period near the bottom to far below a pixel toward the horizon.
Camera camera_at(double x, double z) {
  return Camera::look_at({x, 1.6, z}, {x + 0.1, 0.2, z - 4}, {0, 1, 0}, 50, 160, 120);
}

Frame traced(const Tracer& tracer, const Camera& cam) {
  Frame f(0, cam);
  tracer.trace(f);
  return f;
}

// The warp of `key` into `cam`, uncovered pixels taken from `fill`.
Plane<V3f> warped(const Frame& key, const Frame& fill, const WarpOptions& w,
                  Plane<std::uint8_t>* floor_mask) {
  const WarpedImage out = warp(key, fill.camera, w);
  Plane<V3f> c = fill.color;
  if (floor_mask) *floor_mask = Plane<std::uint8_t>(fill.width(), fill.height(), 0);
  for (std::size_t i = 0; i < c.size(); ++i)
    if (out.covered[i]) {
      c[i] = out.color[i];
      if (floor_mask) (*floor_mask)[i] = out.id[i] == 1 && fill.id[i] == 1;
    }
  return c;
}

TEST(Retexture, WarpedTilesMatchTheTraceOfTheDestination) {
  const Scene scene = floor_scene(tiles());
  const Tracer tracer(scene, options());
  const Frame key = traced(tracer, camera_at(0, 0));
  // 4 cm sideways and 6 cm forward: the sample grid lands between the keyframe's samples.
  const Frame truth = traced(tracer, camera_at(0.04, -0.06));
  Plane<std::uint8_t> floor;
  const Plane<V3f> retextured = warped(key, truth, retexturing_warp(tracer), &floor);
  const Plane<V3f> plain = warped(key, truth, WarpOptions{}, nullptr);
  std::size_t floor_pixels = 0;
  for (std::size_t i = 0; i < floor.size(); ++i) floor_pixels += floor[i];
  ASSERT_GT(floor_pixels, floor.size() / 2);
  const double db_retextured = display_psnr(truth.color, retextured, &floor);
  const double db_plain = display_psnr(truth.color, plain, &floor);
  std::printf("  floor PSNR against the trace: re-textured %.2f dB, plain warp %.2f dB\n",
              db_retextured, db_plain);
  EXPECT_GT(db_retextured, 40.0);
  EXPECT_GT(db_retextured, db_plain + 10.0);
}

TEST(Retexture, PointSampledTilesMatchToo) {
  TraceOptions o = options();
  o.prefilter_textures = false;
  const Scene scene = floor_scene(tiles());
  const Tracer tracer(scene, o);
  const Frame key = traced(tracer, camera_at(0, 0));
  const Frame truth = traced(tracer, camera_at(0.04, -0.06));
  Plane<std::uint8_t> floor;
  const Plane<V3f> retextured = warped(key, truth, retexturing_warp(tracer), &floor);
  // Point samples on either side of a tile edge differ by the whole contrast: only the
  // pixels whose centre falls within rounding of an edge may differ.
  std::size_t off = 0, pixels = 0;
  for (std::size_t i = 0; i < floor.size(); ++i) {
    if (!floor[i]) continue;
    ++pixels;
    off += std::abs(retextured[i].x - truth.color[i].x) > 0.02f * truth.color[i].x;
  }
  ASSERT_GT(pixels, floor.size() / 2);
  EXPECT_LT(off, pixels / 200) << off << " of " << pixels
                               << " floor pixels differ by more than 2 %";
}

TEST(Retexture, IdentityWarpKeepsTheKeyframe) {
  const Scene scene = floor_scene(tiles());
  const Tracer tracer(scene, options());
  const Frame key = traced(tracer, camera_at(0, 0));
  const WarpedImage same = warp(key, key.camera, retexturing_warp(tracer));
  for (std::size_t i = 0; i < key.color.size(); ++i) {
    ASSERT_TRUE(same.covered[i]);
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(same.color[i][c], key.color[i][c], 1e-4f * key.color[i][c] + 1e-7f)
          << "pixel " << i;
  }
}

TEST(Retexture, WithoutPatternsTheWarpIsThePlainOne) {
  Material plain_floor;
  plain_floor.diffuse = V3f(0.6f, 0.6f, 0.6f);
  const Scene scene = floor_scene(plain_floor);
  const Tracer tracer(scene, options());
  const Frame key = traced(tracer, camera_at(0, 0));
  const Camera to = camera_at(0.04, -0.06);
  const WarpedImage a = warp(key, to, retexturing_warp(tracer)),
                    b = warp(key, to, WarpOptions{});
  for (std::size_t i = 0; i < a.color.size(); ++i)
    ASSERT_EQ(a.color[i], b.color[i]) << "pixel " << i;
}

TEST(Retexture, BlackTilesStayFinite) {
  // A channel without albedo carries no shading: the dark cells stay black, never NaN.
  const Scene scene = floor_scene(tiles(V3f(0, 0, 0)));
  const Tracer tracer(scene, options());
  const Frame key = traced(tracer, camera_at(0, 0));
  const Frame truth = traced(tracer, camera_at(0.04, -0.06));
  Plane<std::uint8_t> floor;
  const Plane<V3f> retextured = warped(key, truth, retexturing_warp(tracer), &floor);
  for (std::size_t i = 0; i < retextured.size(); ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_TRUE(std::isfinite(retextured[i][c])) << "pixel " << i;
  EXPECT_GT(display_psnr(truth.color, retextured, &floor), 35.0);
}

}  // namespace
}  // namespace wt
