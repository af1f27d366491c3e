// A view-dependent object the metric cannot judge is re-traced: the atrium's glossy torus
// as the camera nears it (frames 150-175 at 640x480). Only keyframe 150 sees it, from
// farther: its pixels land three to four apart in the middle frame, the holes between
// them are traced (with the highlight where m's eye sees it) and masked from the metric
// with their margin, which leaves it nothing of the torus to compare. The warped pixels
// kept their keyframe's highlight: a grid of dark dots over the traced one's, the worst
// spot of those frames against the reference (1.71 % above 1 JND over frames 125-174,
// the one-sample trace 0.86 %), until the torus was re-traced (1.23 %).
#include "engine/plan/segment_analysis.hpp"
#include "engine/run/render_run.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "engine/scene/camera_path.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace wt {
namespace {

TEST(UnjudgedObject, TheTorusTheCameraNearsIsReTracedThoughTheMetricSeesNoneOfIt) {
  constexpr int kW = 640, kH = 480;
  const Scene scene = make_atrium();
  TraceOptions t;
  t.threads = 2;
  const Tracer tracer(scene, t);
  const Walkthrough walk(atrium_path(), 0, 1);
  auto camera = [&](int f) { return walk.camera(f, kW, kH); };
  Frame a(150, camera(150)), b(175, camera(175));
  tracer.trace(a);
  tracer.trace(b);
  std::uint32_t torus = 0;
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    if (scene.objects[o].name == "glossy torus")
      torus = static_cast<std::uint32_t>(o + 1);
  ASSERT_NE(torus, 0u);

  // The planner as a run sets it up (render_run.cpp).
  PlacementOptions o;
  o.warp = retexturing_warp(tracer);
  const CoverageSampler sampler = coverage_sampler(tracer);
  CoverageOptions coverage;
  coverage.threads = 2;
  o.antialias = [&](const Frame& f, std::span<const Plane<V3f>* const> colors,
                    const Plane<std::uint8_t>& skip, std::span<Plane<V3f>* const> out) {
    coverage_antialias(f, colors, sampler, coverage, out, nullptr, &skip);
  };
  o.highlight = [&](std::uint32_t id, const V3f& p, const V3f& n,
                    std::span<const V3f> eyes, std::span<V3f> highlights) {
    tracer.unshadowed_highlights(id, p, n, eyes, highlights);
  };
  o.threads = 2;
  AnimationQualityMetric metric(kW, kH);
  const Camera before = camera(161), after = camera(163);
  auto analyse = [&](const PlacementOptions& options) {
    return analyse_segment({150, 175}, a, b, camera(162), &before, &after, metric,
                           options);
  };
  auto selected = [&](const SegmentAnalysis& s) {
    return std::binary_search(s.retrace_objects.begin(), s.retrace_objects.end(), torus);
  };
  const SegmentAnalysis r = analyse(o);
  EXPECT_TRUE(selected(r));
  // The premise: by what the metric sees, the torus would have been left to the warps.
  PlacementOptions judged_only = o;
  judged_only.unjudged_share = 1.0;
  EXPECT_FALSE(selected(analyse(judged_only)));
}

}  // namespace
}  // namespace wt
