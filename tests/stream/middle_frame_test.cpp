// A segment's middle frame as the shading source of its other frames' holes
// (engine/warp/middle_frame_records.hpp): the records are the traced diffuse pixels and
// nothing else, with their colour over the albedo; a frame derived with them traces the
// same pixels, keeps every other pixel bit for bit, shades most of its holes from them
// close to the trace, and does not depend on the thread count.
#include "engine/scene/builtin_scenes.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/warp/keyframe_reflections.hpp"
#include "engine/warp/middle_frame_records.hpp"
#include "tests/warp/atrium_keyframes.hpp"
#include "tests/warp/image_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace wt {
namespace {

TEST(MiddleFrameRecords, AreTheTracedDiffusePixelsWithTheirShadingOverTheAlbedo) {
  const Scene scene = make_cornell_box();
  TraceOptions topt;
  topt.light_samples = 4;
  topt.indirect_rays = 0;
  const Tracer tracer(scene, topt);
  const int w = 64, h = 48;
  Frame frame(0, cornell_path().pose(10).camera(w, h));
  tracer.trace(frame);
  // Half the pixels traced (a checkerboard); one traced pixel not a number, one at
  // infinity: neither is a record.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) frame.traced(x, y) = (x + y) % 2 == 0;
  frame.color(10, 20) = V3f(std::numeric_limits<float>::quiet_NaN(), 0, 0);
  frame.depth(30, 20) = std::numeric_limits<float>::infinity();
  std::size_t expected = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t id = frame.id(x, y);
      if (!frame.traced(x, y) || id == 0 || !std::isfinite(frame.depth(x, y)) ||
          !std::isfinite(frame.color(x, y).x))
        continue;
      const Material& m = scene.materials[scene.objects[id - 1].material];
      expected += m.kind == MaterialClass::Diffuse && m.diffuse_map < 0;
    }
  ASSERT_GT(expected, 500u);
  const SecondaryHits records = middle_frame_records(frame, scene, true, SIZE_MAX);
  ASSERT_EQ(records.size(), expected);
  // In raster order: each record is its pixel's point, normal, object and colour over
  // the albedo (the records keep half floats).
  std::size_t k = 0;
  for (int y = 0; y < h && k < records.size(); ++y)
    for (int x = 0; x < w && k < records.size(); ++x) {
      const std::uint32_t id = frame.id(x, y);
      if (!frame.traced(x, y) || id == 0 || !std::isfinite(frame.depth(x, y)) ||
          !std::isfinite(frame.color(x, y).x))
        continue;
      const Material& m = scene.materials[scene.objects[id - 1].material];
      if (m.kind != MaterialClass::Diffuse) continue;
      const SecondaryHit& r = records[k++];
      ASSERT_EQ(r.id, id);
      const Imath::V3d p = frame.camera.unproject(x + 0.5, y + 0.5, frame.depth(x, y));
      EXPECT_NEAR(r.position.x, p.x, 1e-4 * (1 + std::abs(p.x)));
      EXPECT_NEAR(r.position.z, p.z, 1e-4 * (1 + std::abs(p.z)));
      EXPECT_GT(r.normal().dot(frame.normal(x, y)), 0.9999f);
      EXPECT_GT(r.footprint, 0.0f);
      const V3f back = r.shading() * m.diffuse;
      EXPECT_NEAR(back.y, frame.color(x, y).y, 2e-3f * frame.color(x, y).y + 1e-5f);
    }
  EXPECT_EQ(k, records.size());
  // The cap keeps the first ones; none asked, none given.
  const SecondaryHits first = middle_frame_records(frame, scene, true, 10);
  ASSERT_EQ(first.size(), 10u);
  EXPECT_EQ(std::memcmp(first.data(), records.data(), 10 * sizeof(SecondaryHit)), 0);
  EXPECT_TRUE(middle_frame_records(frame, scene, true, 0).empty());
  EXPECT_EQ(middle_frame_record_cap(640, 480), 76800u);
  EXPECT_EQ(middle_frame_record_cap(0, 480), 0u);
}

// The atrium's segment 100-125 (its right arch's pier uncovers an aisle that neither
// keyframe sees), at 160x120: frames 106 and 118 with and without the middle frame
// 112's records.
TEST(MiddleFrame, ShadesMostHolesOfItsSegmentCloseToTheTraceAndChangesNothingElse) {
  const Scene scene = make_atrium();
  TraceOptions topt;
  topt.threads = 2;
  const Tracer tracer(scene, topt);
  const CameraPath path = atrium_path();
  const int w = 160, h = 120, a = 100, b = 125, m = 112;
  // As the keyframe stage holds them: with their shading planes.
  const testing::KeyframePair keys = testing::atrium_keyframes(tracer, a, b);
  const Frame &key_a = keys.a, &key_b = keys.b;
  DeriveStats ms;
  DeriveOptions middle_options;  // its records as the tracer shaded them
  middle_options.traced_from_keyframes = false;
  const Frame middle = derive_frame(m, path.pose(m).camera(w, h), key_a, key_b, tracer,
                                    middle_options, &ms);
  const KeyframeReflections records(middle_frame_records(
      middle, scene, tracer.options().prefilter_textures, middle_frame_record_cap(w, h)));
  ASSERT_GT(records.size(), 200u);
  for (const int f : {106, 118}) {
    const Camera cam = path.pose(f).camera(w, h);
    DeriveOptions traced, shaded, one_thread;
    shaded.middle = one_thread.middle = &records;
    // The records' share of the holes (the keyframes' pixels serve none of this test's).
    traced.traced_from_keyframes = shaded.traced_from_keyframes =
        one_thread.traced_from_keyframes = false;
    one_thread.warp.threads = one_thread.blend.threads = 1;
    DeriveStats ts, ss;
    const Frame plain = derive_frame(f, cam, key_a, key_b, tracer, traced, &ts);
    const Frame fast = derive_frame(f, cam, key_a, key_b, tracer, shaded, &ss);
    const Frame fast1 = derive_frame(f, cam, key_a, key_b, tracer, one_thread);
    EXPECT_EQ(std::memcmp(fast.color.data(), fast1.color.data(), fast.color.bytes()), 0);
    // The same pixels traced, the same G-buffer; only traced pixels' colour may change.
    EXPECT_EQ(ss.holes, ts.holes);
    EXPECT_EQ(ss.traced, ts.traced);
    EXPECT_EQ(std::memcmp(fast.traced.data(), plain.traced.data(), fast.traced.bytes()),
              0);
    EXPECT_EQ(std::memcmp(fast.depth.data(), plain.depth.data(), fast.depth.bytes()), 0);
    EXPECT_EQ(std::memcmp(fast.id.data(), plain.id.data(), fast.id.bytes()), 0);
    Plane<std::uint8_t> holes(w, h, 0);
    for (std::size_t i = 0; i < holes.size(); ++i) {
      if (!plain.traced[i]) {
        ASSERT_EQ(fast.color[i], plain.color[i]);
      }
      holes[i] = plain.traced[i];
    }
    // The hole pixels shaded from the records agree with the trace's (which is the
    // frame's own trace there) as a warp's pixels do.
    const testing::Psnr psnr = testing::display_psnr(fast.color, plain.color, &holes);
    std::printf(
        "  frame %d: %zu holes, %zu shaded from the middle frame's %zu records, "
        "PSNR %.2f dB on the traced pixels against their trace\n",
        f, ts.holes, ss.from_middle, records.size(), psnr.db);
    EXPECT_GT(static_cast<double>(ss.from_middle), 0.3 * static_cast<double>(ts.holes));
    EXPECT_LE(ss.from_middle, ss.traced);
    EXPECT_EQ(ts.from_middle, 0u);
    EXPECT_GE(psnr.db, 45.0);
  }
}

}  // namespace
}  // namespace wt
