// Derived in-between frames of diffuse scenes against a ray trace of the same camera:
// keyframes 8 frames apart, the frame in the middle (the farthest from both). PSNR on
// the pixels that were not holes and lie at least 2 pixels from a depth or id edge must
// reach 40 dB (the all-pixel figure is printed too); holes may cover at most 1.5 times
// the truly disoccluded pixels (whose surface neither keyframe sees) plus 0.1 % of the
// frame; the traced mask is exactly the holes and the pixels around failed visibility
// probes; pixels that show another object than the trace are at most 0.2 %.
#include "engine/stream/derive_frame.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "tests/warp/atrium_keyframes.hpp"
#include "tests/warp/image_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace wt {
namespace {

// The atrium made view-independent: glossy, mirror and glass become diffuse, and the
// floor tiles (which alias at one sample per pixel) become plain.
Scene diffuse_atrium() {
  Scene s = make_atrium();
  for (Material& m : s.materials) {
    if (is_view_dependent(m.kind)) {
      m.kind = MaterialClass::Diffuse;
      m.specular = V3f(0, 0, 0);
      if (m.diffuse.x + m.diffuse.y + m.diffuse.z < 0.3f)
        m.diffuse = V3f(0.5f, 0.5f, 0.5f);
    }
    m.pattern = Pattern::None;
  }
  return s;
}

// Whether the surface a pixel of `frame` shows is seen by `key`: its point projects
// inside the key's image, in front, onto the same object, with a depth inside the range
// of the key's four nearest samples there (so a slanted surface needs no fixed
// tolerance).
bool seen_by(const Frame& key, const Frame& frame, int x, int y) {
  const std::uint32_t id = frame.id(x, y);
  double z = 0;
  V2d s;
  if (id) {
    s = key.camera.project(frame.camera.unproject(x + 0.5, y + 0.5, frame.depth(x, y)),
                           &z);
  } else {
    s = key.camera.project(key.camera.eye + frame.camera.ray_direction(x + 0.5, y + 0.5),
                           &z);
  }
  if (!(z > 0 && s.x >= 0 && s.y >= 0 && s.x < key.width() && s.y < key.height()))
    return false;
  const int x0 = static_cast<int>(std::floor(s.x - 0.5)),
            y0 = static_cast<int>(std::floor(s.y - 0.5));
  double lo = 1e300, hi = -1e300;
  bool any = false;
  for (int yy = std::max(0, y0); yy <= std::min(key.height() - 1, y0 + 1); ++yy)
    for (int xx = std::max(0, x0); xx <= std::min(key.width() - 1, x0 + 1); ++xx) {
      if (key.id(xx, yy) != id) continue;
      if (!id) return true;
      lo = std::min(lo, double(key.depth(xx, yy)));
      hi = std::max(hi, double(key.depth(xx, yy)));
      any = true;
    }
  return any && z >= lo * 0.99 && z <= hi * 1.01;
}

class DerivedFrame : public ::testing::Test {
 protected:
  void check(const Scene& scene, const CameraPath& path, int a, int w, int h,
             const char* name) {
    TraceOptions topt;
    topt.threads = 2;
    const Tracer tracer(scene, topt);
    const int b = a + 8, m = a + 4;
    Frame key_a(a, path.pose(a).camera(w, h)), key_b(b, path.pose(b).camera(w, h)),
        truth(m, path.pose(m).camera(w, h));
    tracer.trace(key_a);
    tracer.trace(key_b);
    tracer.trace(truth);
    DeriveStats stats;
    const Frame derived = derive_frame(m, truth.camera, key_a, key_b, tracer, {}, &stats);

    const std::size_t n = derived.color.size();
    std::size_t traced = 0, disoccluded = 0, wrong_id = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        traced += derived.traced(x, y);
        if (!seen_by(key_a, truth, x, y) && !seen_by(key_b, truth, x, y)) ++disoccluded;
      }
    EXPECT_EQ(traced, stats.holes + stats.unseen + stats.edges);
    const Plane<std::uint8_t> edge = testing::near_edges(truth.depth, truth.id, 1);
    Plane<std::uint8_t> use(w, h, 0);
    for (std::size_t i = 0; i < n; ++i) {
      use[i] = !derived.traced[i] && !edge[i];
      if (use[i] && derived.id[i] != truth.id[i]) ++wrong_id;
    }
    const testing::Psnr masked = testing::display_psnr(derived.color, truth.color, &use);
    const testing::Psnr all = testing::display_psnr(derived.color, truth.color);
    const double total = static_cast<double>(n);
    auto percent = [&](std::size_t k) { return 100.0 * static_cast<double>(k) / total; };
    std::printf(
        "  %s frames %d-%d-%d at %dx%d: PSNR %.2f dB on %zu warped pixels away from "
        "edges (%.1f %%), "
        "%.2f dB on all pixels; holes %zu (%.3f %%), truly disoccluded %zu (%.3f %%); "
        "wrong ids %zu\n",
        name, a, m, b, w, h, masked.db, masked.pixels, percent(masked.pixels), all.db,
        stats.holes, percent(stats.holes), disoccluded, percent(disoccluded), wrong_id);
    EXPECT_GE(masked.db, 40.0);
    // The trace of the same camera is the truth of what is in view: a derived pixel that
    // was not traced shows the trace's object (away from edges, where a pixel's shift is
    // sampling), bar a few pixels (tests/stream/visibility_test takes the same bound).
    EXPECT_LE(static_cast<double>(wrong_id), 0.002 * static_cast<double>(masked.pixels));
    EXPECT_GT(masked.pixels, n / 2) << "most of the frame must be measured";
    EXPECT_LE(static_cast<double>(stats.holes),
              1.5 * static_cast<double>(disoccluded) + 0.001 * total);
    // The G-buffer comes along: depth finite or +inf, never NaN; ids where the colour is.
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_FALSE(std::isnan(derived.depth[i]));
      ASSERT_TRUE(std::isfinite(derived.color[i].x));
    }
  }
};

TEST_F(DerivedFrame, CornellBoxIsAccurateAndHolesAreDisocclusions) {
  const Scene scene = make_cornell_box();
  check(scene, cornell_path(), 20, 320, 240, "cornell");
}

TEST_F(DerivedFrame, DiffuseAtriumIsAccurateAndHolesAreDisocclusions) {
  const Scene scene = diffuse_atrium();
  check(scene, atrium_path(), 100, 320, 240, "atrium");
}

TEST_F(DerivedFrame, DiffuseAtriumWalkingForward) {
  const Scene scene = diffuse_atrium();
  check(scene, atrium_path(), 20, 320, 240, "atrium");
}

// The Cornell box's keyframes 10 and 18 and a full trace of frame 13 between them, at
// 96 x 72, with a cheap tracer (few light samples, no indirect light).
struct CornellSegment {
  static constexpr int w = 96, h = 72;
  Scene scene = make_cornell_box();
  Tracer tracer{scene, [] {
                  TraceOptions t;
                  t.light_samples = 4;
                  t.indirect_rays = 0;
                  return t;
                }()};
  CameraPath path = cornell_path();
  Frame a{10, path.pose(10).camera(w, h)}, b{18, path.pose(18).camera(w, h)};
  Camera cam = path.pose(13).camera(w, h);
  Frame full{13, cam};
  CornellSegment() {
    tracer.trace(a);
    tracer.trace(b);
    tracer.trace(full);
  }
};

TEST(DeriveFrame, RetracedObjectsAreTracedAndThreadsChangeNothing) {
  const CornellSegment s;
  const Tracer& tracer = s.tracer;
  const int w = s.w, h = s.h;
  const Frame &a = s.a, &b = s.b, &full = s.full;
  const Camera& cam = s.cam;
  // The object at the image centre (a box or a wall) is re-traced: its pixels, whatever
  // the blend showed there, come from the tracer.
  const std::uint32_t object = full.id(w / 2, h / 2);
  ASSERT_NE(object, 0u);
  DeriveOptions one, two;
  one.warp.threads = one.blend.threads = 1;
  two.warp.threads = two.blend.threads = 2;
  one.retrace_objects = two.retrace_objects = {object};
  // Every traced pixel shaded by the tracer (else the diffuse ones take the keyframes'
  // shading where those show their point: ObjectEdges below).
  one.traced_from_keyframes = two.traced_from_keyframes = false;
  DeriveStats stats;
  DeriveWorkspace ws;
  const Frame f1 = derive_frame(13, cam, a, b, tracer, one, &stats);
  const Frame f2 = derive_frame(13, cam, a, b, tracer, two, nullptr, &ws);
  EXPECT_EQ(std::memcmp(f1.color.data(), f2.color.data(), f1.color.bytes()), 0);
  EXPECT_EQ(std::memcmp(f1.depth.data(), f2.depth.data(), f1.depth.bytes()), 0);
  EXPECT_EQ(std::memcmp(f1.id.data(), f2.id.data(), f1.id.bytes()), 0);
  EXPECT_EQ(std::memcmp(f1.traced.data(), f2.traced.data(), f1.traced.bytes()), 0);
  // Every pixel where the blend shows the object (a derive without re-tracing tells) is
  // traced, and every traced pixel equals a full trace of the frame there.
  DeriveOptions plain_options;  // where the blend shows the object (edges too)
  plain_options.trace_edges = false;
  const Frame plain = derive_frame(13, cam, a, b, tracer, plain_options);
  std::size_t traced = 0, blended_object = 0;
  for (std::size_t i = 0; i < f1.traced.size(); ++i) {
    traced += f1.traced[i];
    if (!plain.traced[i] && plain.id[i] == object) {
      ++blended_object;
      ASSERT_EQ(f1.traced[i], 1);
    }
    if (f1.traced[i]) {
      ASSERT_EQ(f1.color[i], full.color[i]);
      ASSERT_EQ(f1.depth[i], full.depth[i]);
    }
  }
  EXPECT_EQ(traced, stats.traced);
  EXPECT_EQ(stats.holes + stats.objects + stats.unseen + stats.edges, stats.traced);
  EXPECT_EQ(stats.objects, blended_object);
  EXPECT_GE(stats.objects, 200u);
  // Reusing a workspace gives the same frame again.
  const Frame f3 = derive_frame(13, cam, a, b, tracer, two, nullptr, &ws);
  EXPECT_EQ(std::memcmp(f3.color.data(), f2.color.data(), f3.color.bytes()), 0);
}

TEST(ObjectEdges, ThePixelsWhereTwoObjectsMeetAreMarkedNotThoseAtTheBackground) {
  // Object 1 on the left, object 2 on the right, background (0) in the top row.
  Plane<std::uint32_t> id(6, 4, 1u);
  for (int y = 0; y < 4; ++y)
    for (int x = 3; x < 6; ++x) id(x, y) = 2;
  for (int x = 0; x < 6; ++x) id(x, 0) = 0;
  Plane<std::uint8_t> mask(6, 4, 0);
  mask(2, 3) = 1;  // already traced (a hole): not counted again
  EXPECT_EQ(mark_object_edges(id, mask), 5u);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) {
      const bool edge = y > 0 && (x == 2 || x == 3);  // beside the other object
      EXPECT_EQ(mask(x, y), edge ? 1 : 0) << x << "," << y;
    }
  Plane<std::uint8_t> none(6, 4, 0);
  Plane<std::uint32_t> one(6, 4, 7u);
  EXPECT_EQ(mark_object_edges(one, none), 0u);
}

TEST(ObjectEdges, ADerivedFramesEdgesAreTracedAndAreTheTracesPixels) {
  const CornellSegment s;
  const Tracer& tracer = s.tracer;
  const int w = s.w, h = s.h;
  const Frame &a = s.a, &b = s.b, &full = s.full;
  const Camera& cam = s.cam;
  DeriveOptions warped, shaded;
  warped.trace_edges = false;
  shaded.traced_from_keyframes = false;
  DeriveStats with, without, shaded_stats;
  const Frame f = derive_frame(13, cam, a, b, tracer, DeriveOptions{}, &with);
  const Frame g = derive_frame(13, cam, a, b, tracer, shaded, &shaded_stats);
  (void)derive_frame(13, cam, a, b, tracer, warped, &without);
  EXPECT_EQ(without.edges, 0u);
  EXPECT_GT(with.edges, 100u);  // the box's outlines and the room's corners
  EXPECT_EQ(with.traced, without.traced + with.edges);
  EXPECT_EQ(shaded_stats.traced, with.traced);
  EXPECT_EQ(shaded_stats.from_keyframes, 0u);
  // Most edge pixels are diffuse points that a keyframe shows: their shading is taken
  // from there.
  EXPECT_GT(static_cast<double>(with.from_keyframes),
            0.5 * static_cast<double>(with.edges));
  EXPECT_LE(with.from_keyframes, with.traced);
  std::size_t traced = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      traced += f.traced(x, y);
      ASSERT_EQ(g.traced(x, y), f.traced(x, y));
      if (f.traced(x, y)) {
        // The trace's surface; its colour the trace's where shaded by the tracer.
        ASSERT_EQ(f.id(x, y), full.id(x, y)) << x << "," << y;
        ASSERT_EQ(f.depth(x, y), full.depth(x, y)) << x << "," << y;
        ASSERT_EQ(g.color(x, y), full.color(x, y)) << x << "," << y;
        continue;
      }
      ASSERT_EQ(g.color(x, y), f.color(x, y));
      // Two untraced neighbours (both as the blend gave them) show one object, or one
      // of them the background: else both would have been traced.
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h || f.traced(xx, yy) ||
              f.id(xx, yy) == 0)
            continue;
          ASSERT_TRUE(f.id(x, y) == 0 || f.id(xx, yy) == f.id(x, y)) << x << "," << y;
        }
    }
  EXPECT_EQ(traced, with.traced);
  EXPECT_LT(without.traced, with.traced);
}

TEST(ObjectEdges, TracedPixelsShadedFromTheKeyframesAgreeWithTheTracersShading) {
  // The atrium's segment 100-125 at 160 x 120, its keyframes with their shading planes
  // as the keyframe stage holds them; frames 106 and 118 derived with their traced
  // diffuse pixels (edges, holes) shaded from the keyframes, and by the tracer.
  const Scene scene = make_atrium();
  TraceOptions topt;
  topt.threads = 2;
  const Tracer tracer(scene, topt);
  const CameraPath path = atrium_path();
  const int w = 160, h = 120;
  const testing::KeyframePair keys = testing::atrium_keyframes(tracer, 100, 125);
  const Frame &key_a = keys.a, &key_b = keys.b;
  for (const int f : {106, 118}) {
    const Camera cam = path.pose(f).camera(w, h);
    DeriveOptions shaded, one_thread, edges_warped;
    shaded.traced_from_keyframes = false;
    edges_warped.trace_edges = false;
    one_thread.warp.threads = one_thread.blend.threads = 1;
    DeriveStats ks, ss;
    const Frame looked_up = derive_frame(f, cam, key_a, key_b, tracer, {}, &ks);
    const Frame traced = derive_frame(f, cam, key_a, key_b, tracer, shaded, &ss);
    const Frame looked_up1 = derive_frame(f, cam, key_a, key_b, tracer, one_thread);
    const Frame warp_only = derive_frame(f, cam, key_a, key_b, tracer, edges_warped);
    EXPECT_EQ(std::memcmp(looked_up.color.data(), looked_up1.color.data(),
                          looked_up.color.bytes()),
              0);
    EXPECT_EQ(ks.traced, ss.traced);
    Frame full(f, cam);
    tracer.trace(full);
    Plane<std::uint8_t> taken(w, h, 0), warped(w, h, 0);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < taken.size(); ++i) {
      ASSERT_EQ(looked_up.traced[i], traced.traced[i]);
      ASSERT_EQ(looked_up.id[i], traced.id[i]);
      if (!traced.traced[i]) {
        ASSERT_EQ(looked_up.color[i], traced.color[i]);
        continue;
      }
      differ += looked_up.color[i] != traced.color[i];
      taken[i] = 1;
      // The edge pixels shaded from the keyframes where the warps (the edges not
      // traced) show the trace's surface: for comparison, the warp's colour there.
      warped[i] = looked_up.color[i] != traced.color[i] && !warp_only.traced[i] &&
                  warp_only.id[i] == full.id[i];
    }
    // Most traced pixels are edges between diffuse objects, and their points are seen
    // by a keyframe; only those change, and they agree with the trace at least as well
    // as the warp's colours there do (where the warp shows the trace's surface).
    const testing::Psnr lookup_psnr =
        testing::display_psnr(looked_up.color, full.color, &warped);
    const testing::Psnr warp_psnr =
        testing::display_psnr(warp_only.color, full.color, &warped);
    std::printf(
        "  frame %d: %zu traced (%zu edges), %zu shaded from the keyframes, %zu "
        "differ; against the trace where the warp shows its surface: %.2f dB, the "
        "warp's %.2f dB\n",
        f, ks.traced, ks.edges, ks.from_keyframes, differ, lookup_psnr.db, warp_psnr.db);
    EXPECT_GT(static_cast<double>(ks.from_keyframes),
              0.5 * static_cast<double>(ks.edges));
    // Only the looked-up pixels may change (one could equal the tracer's, e.g. black).
    EXPECT_LE(differ, ks.from_keyframes);
    EXPECT_GT(static_cast<double>(differ), 0.5 * static_cast<double>(ks.edges));
    EXPECT_EQ(ss.from_keyframes, 0u);
    EXPECT_GE(lookup_psnr.db, warp_psnr.db);
  }
}

}  // namespace
}  // namespace wt
