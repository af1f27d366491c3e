// The filter on the atrium's finely tiled floor (object 1) where it aliases at one sample
// per pixel: point-sampled, as a renderer without texture filtering gives it (the tracer
// prefilters its patterns by default, and then the floor no longer aliases and there is
// little for the filter to do there; its work is on geometric edges). Filtered 1-sample
// frames against the adaptive-supersampled reference (point-sampled too), beside
// the two ablations (spatial only; along the time axis without motion compensation), and
// the flicker of floor points followed along the flow. Reduced size to stay fast.
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/filter/filter_quality.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/pixel_flow.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <tuple>
#include <utility>
#include <vector>

namespace wt {
namespace {

using Variant = FilterOptions::Variant;

// 320x240: at 160x120 the path moves the floor by well under a pixel a frame, so the
// time axis and the trajectory coincide and the comparison says little.
constexpr int kWidth = 320, kHeight = 240;
constexpr int kCentre =
    100;  // down the nave: the floor fills a quarter of the view  // a stretch of the
          // built-in path with the floor in view and motion

TEST(AtriumFloor, FilteredFramesAreCloserToTheReferenceAndFlickerLess) {
  const Scene scene = make_atrium();
  const CameraPath path = atrium_path();
  TraceOptions topt;
  topt.threads = 2;
  topt.prefilter_textures = false;
  const Tracer tracer(scene, topt);
  // Frames kCentre - 4 .. kCentre + 5: the windows of kCentre and kCentre + 1.
  std::vector<Frame> frames;
  for (int k = -4; k <= 5; ++k) {
    frames.emplace_back(kCentre + k, path.pose(kCentre + k).camera(kWidth, kHeight));
    tracer.trace(frames.back());
  }
  const Frame& centre = frames[4];
  Frame reference(kCentre, centre.camera);
  tracer.trace_reference(reference);

  std::vector<const Frame*> window;
  for (const Frame& f : frames) window.push_back(&f);
  const std::span<const Frame*const> w0(window.data(), 9), w1(window.data() + 1, 9);
  auto run = [&](Variant v, std::span<const Frame* const> w) {
    FilterOptions o;
    o.variant = v;
    return filter_frame(w, 4, o);
  };
  const Plane<V3f> mc = run(Variant::MotionCompensated, w0),
                   spatial = run(Variant::SpatialOnly, w0),
                   axis = run(Variant::TimeAxis, w0),
                   mc_next = run(Variant::MotionCompensated, w1);

  Plane<std::uint8_t> floor(kWidth, kHeight, 0);
  std::size_t floor_pixels = 0;
  for (std::size_t i = 0; i < floor.size(); ++i) {
    floor[i] = centre.id[i] == 1 && reference.id[i] == 1;
    floor_pixels += floor[i];
  }
  ASSERT_GT(floor_pixels, floor.size() / 5)
      << "the floor should fill a good part of the view";

  const FrameFlow flow =
      frame_flow(centre.camera, centre.depth, &frames[3].camera, &frames[3].depth,
                 &frames[5].camera, &frames[5].depth);
  const Plane<V2f> velocity = image_velocity(flow);
  AnimationQualityMetric aqm(kWidth, kHeight);
  auto share = [&](const Plane<V3f>& test) {
    const AqmResult r = aqm.compare(reference.color, test, velocity);
    return std::pair{r.share_above_1jnd, share_at_least(r.probability, 0.75f, &floor)};
  };
  struct Row {
    const char* name;
    const Plane<V3f>* image;
    double psnr, share, floor_share;
  };
  std::vector<Row> rows = {{"unfiltered", &centre.color, 0, 0, 0},
                           {"motion-compensated", &mc, 0, 0, 0},
                           {"spatial only", &spatial, 0, 0, 0},
                           {"time axis", &axis, 0, 0, 0}};
  for (Row& r : rows) {
    r.psnr = display_psnr(reference.color, *r.image, &floor);
    std::tie(r.share, r.floor_share) = share(*r.image);
    std::printf(
        "  %-20s floor PSNR %6.2f dB, share above 1 JND %6.2f %% (on the floor %6.2f "
        "%%)\n",
        r.name, r.psnr, 100 * r.share, 100 * r.floor_share);
  }
  const PixelFlow to_next =
      pixel_flow(centre.camera, centre.depth, frames[5].camera, &frames[5].depth);
  const double flicker_raw = flicker(centre.color, frames[5].color, to_next, &floor);
  const double flicker_mc = flicker(mc, mc_next, to_next, &floor);
  std::printf("  floor flicker: unfiltered %.4f, filtered %.4f (%.1f %% less)\n",
              flicker_raw, flicker_mc, 100 * (1 - flicker_mc / flicker_raw));

  // The share above 1 JND is taken over the whole frame: on the floor itself it saturates
  // near 100 % for every variant (the reference keeps a high-contrast moire of the 3 cm
  // tiles that no 1-sample method reproduces), so it cannot rank them there.
  const Row &raw = rows[0], &m = rows[1], &s = rows[2], &t = rows[3];
  EXPECT_GE(m.psnr, raw.psnr + 1.0);
  EXPECT_LT(m.share, raw.share);
  EXPECT_GT(m.psnr, s.psnr);
  EXPECT_GT(m.psnr, t.psnr);
  EXPECT_LT(m.share, s.share);
  EXPECT_LT(m.share, t.share);
  EXPECT_LE(flicker_mc, 0.7 * flicker_raw);
}

}  // namespace
}  // namespace wt
