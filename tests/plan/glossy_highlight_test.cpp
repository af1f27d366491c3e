// The segment analysis and a highlight that neither keyframe sees: a lacquered floor
// panel reflects a small lamp toward the camera only from the middle of a sideways walk.
// Both keyframes show the panel without a highlight and their warps agree, so the
// metric, comparing the warps with each other, sees nothing; the derived frames would
// miss the highlight. With the predicted highlight (Tracer::unshadowed_highlight) the
// comparison shows it and the panel is re-traced.
#include "engine/plan/segment_analysis.hpp"
#include "engine/scene/builder.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/direct_light.hpp"
#include "engine/trace/embree_scene.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace wt {
namespace {

constexpr int kW = 128, kH = 96;

struct Room {
  Scene scene;
  std::uint32_t panel = 0;
};

// The floor panel spans x in [-0.4, 0.4], z in [3, 5]; the lamp, a 0.3 m square facing
// down at (0, 2, 8), is reflected toward an eye at (x, 1.5, 0) from the panel's point
// (0.57 x, 0, 3.43): on the panel only while |x| < 0.7.
Room make_room() {
  SceneBuilder b("lacquer");
  Material grey;
  grey.diffuse = {0.5f, 0.5f, 0.5f};
  Material lacquer;
  lacquer.kind = MaterialClass::Glossy;
  lacquer.diffuse = {0.1f, 0.1f, 0.1f};
  lacquer.specular = {0.6f, 0.6f, 0.6f};
  lacquer.exponent = 1000.0f;
  Material lamp;
  lamp.kind = MaterialClass::Emissive;
  lamp.emission = {40.0f, 40.0f, 40.0f};
  add_quad(b.add_object("floor", b.add_material(grey)), {-6, -0.01f, -2},
           {-6, -0.01f, 10}, {6, -0.01f, 10}, {6, -0.01f, -2}, 4, 4);
  add_quad(b.add_object("back wall", b.add_material(grey)), {-6, -0.01f, 10}, {-6, 4, 10},
           {6, 4, 10}, {6, -0.01f, 10}, 4, 2);  // facing -z
  Room r;
  add_quad(b.add_object("panel", b.add_material(lacquer)), {-0.4f, 0, 3}, {-0.4f, 0, 5},
           {0.4f, 0, 5}, {0.4f, 0, 3}, 4, 8);
  r.panel = static_cast<std::uint32_t>(b.scene().objects.size());
  // Wound to face down (-y).
  add_quad(b.add_object("lamp", b.add_material(lamp)), {-0.15f, 2, 7.85f},
           {0.15f, 2, 7.85f}, {0.15f, 2, 8.15f}, {-0.15f, 2, 8.15f});
  r.scene = b.finish();
  return r;
}

Camera camera_at(double x) {
  return Camera::look_at({x, 1.5, 0}, {0, 0, 4}, {0, 1, 0}, 50.0, kW, kH);
}

// The eye walks from x = -2 (frame 0) to x = 2 (frame 24).
Camera camera_of(int frame) { return camera_at(-2.0 + 4.0 * frame / 24.0); }

// The light the panel sends to the camera: its pixels' luminance, summed.
double panel_luminance(const Frame& f, std::uint32_t panel) {
  double sum = 0;
  for (std::size_t i = 0; i < f.color.size(); ++i)
    if (f.id[i] == panel) sum += luminance(f.color[i]);
  return sum;
}

class GlossyHighlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new Room(make_room());
    TraceOptions t;
    t.indirect_rays = 0;
    tracer_ = new Tracer(room_->scene, t);
    key_a_ = new Frame(0, camera_of(0));
    key_b_ = new Frame(24, camera_of(24));
    tracer_->trace(*key_a_);
    tracer_->trace(*key_b_);
  }
  static void TearDownTestSuite() {
    delete key_a_;
    delete key_b_;
    delete tracer_;
    delete room_;
  }
  SegmentAnalysis analyse(bool predict, AnimationQualityMetric* given = nullptr,
                          WarpPair* warps = nullptr) const {
    PlacementOptions o;
    o.warp = retexturing_warp(*tracer_);
    if (predict)
      o.highlight = [](std::uint32_t id, const V3f& p, const V3f& n,
                       std::span<const V3f> eyes, std::span<V3f> highlights) {
        tracer_->unshadowed_highlights(id, p, n, eyes, highlights);
      };
    std::unique_ptr<AnimationQualityMetric> own;
    AnimationQualityMetric& metric =
        given ? *given : *(own = std::make_unique<AnimationQualityMetric>(kW, kH));
    const Camera before = camera_of(11), after = camera_of(13);
    return analyse_segment({0, 24}, *key_a_, *key_b_, camera_of(12), &before, &after,
                           metric, o, warps);
  }
  static bool selected(const SegmentAnalysis& a, std::uint32_t id) {
    return std::binary_search(a.retrace_objects.begin(), a.retrace_objects.end(), id);
  }
  static Room* room_;
  static Tracer* tracer_;
  static Frame *key_a_, *key_b_;
};
Room* GlossyHighlight::room_ = nullptr;
Tracer* GlossyHighlight::tracer_ = nullptr;
Frame* GlossyHighlight::key_a_ = nullptr;
Frame* GlossyHighlight::key_b_ = nullptr;

TEST_F(GlossyHighlight, TheSceneHasAHighlightOnlyAtTheMiddleOfTheWalk) {
  // The premise: traced at frame 12 the panel is far brighter than at the keyframes.
  Frame m(12, camera_of(12));
  tracer_->trace(m);
  const double at_m = panel_luminance(m, room_->panel);
  EXPECT_GT(at_m, 3.0 * panel_luminance(*key_a_, room_->panel));
  EXPECT_GT(at_m, 3.0 * panel_luminance(*key_b_, room_->panel));
}

TEST_F(GlossyHighlight, TheWarpsAloneDoNotSeeItThePredictedHighlightReTracesThePanel) {
  const SegmentAnalysis without = analyse(false);
  ASSERT_TRUE(without.specular_analysis);
  EXPECT_FALSE(selected(without, room_->panel));  // the blind spot
  const SegmentAnalysis with = analyse(true);
  EXPECT_TRUE(selected(with, room_->panel));
  // Only the glossy panel: the diffuse floor and wall are never candidates.
  for (std::uint32_t id : with.retrace_objects) EXPECT_EQ(id, room_->panel);
}

// The analysis takes turns with the derived frames' warps: once both of its warps are
// made their scratch goes, and once it has compared, the metric's; the plan counts the
// larger of the two, not their sum. Its decisions do not depend on it.
TEST_F(GlossyHighlight, TheAnalysisFreesItsWarpsScratchAndTheMetrics) {
  AnimationQualityMetric metric(kW, kH);
  WarpPair warps;
  const SegmentAnalysis first = analyse(true, &metric, &warps);
  EXPECT_EQ(warps.scratch.allocated_bytes(), 0u);
  EXPECT_EQ(metric.allocated_bytes(), AnimationQualityMetric::working_set_bytes(kW, kH) -
                                          AnimationQualityMetric::scratch_bytes(kW, kH));
  const SegmentAnalysis fresh = analyse(true);
  EXPECT_EQ(first.retrace_objects, fresh.retrace_objects);
  EXPECT_EQ(first.share_above_1jnd, fresh.share_above_1jnd);
  EXPECT_EQ(first.max_probability, fresh.max_probability);
  // What the run plans for the analysis besides deriving: the metric's bank and tables,
  // and whatever of the rest the warps' scratch does not cover.
  const std::size_t resident = AnimationQualityMetric::resident_bytes(kW, kH);
  const std::size_t beyond = analysis_beyond_derive_bytes(kW, kH, 2);
  EXPECT_GE(beyond, resident);
  EXPECT_EQ(beyond - resident,
            std::max(AnimationQualityMetric::working_set_bytes(kW, kH) - resident +
                         analysis_working_set_bytes(kW, kH),
                     WarpWorkspace::bytes_for(kW, kH, true)) -
                WarpWorkspace::bytes_for(kW, kH, true));
  // A warp after the analysis allocates its scratch again.
  warp(*key_a_, camera_of(6), warps.from_a, retexturing_warp(*tracer_), &warps.scratch);
  EXPECT_GT(warps.scratch.allocated_bytes(), 0u);
}

TEST_F(GlossyHighlight, TheReTracedDerivedFrameShowsTheHighlight) {
  const SegmentAnalysis a = analyse(true);
  DeriveOptions d;
  d.warp = retexturing_warp(*tracer_);
  d.retrace_objects = a.retrace_objects;
  const Frame derived = derive_frame(12, camera_of(12), *key_a_, *key_b_, *tracer_, d);
  Frame traced(12, camera_of(12));
  tracer_->trace(traced);
  const double want = panel_luminance(traced, room_->panel);
  EXPECT_NEAR(panel_luminance(derived, room_->panel), want, 0.02 * want);
}

TEST(UnshadowedHighlight, EqualsTheShadedHighlightWhereNothingShadowsAndIsZeroElsewhere) {
  const Room room = make_room();
  TraceOptions t;
  t.indirect_rays = 0;
  const Tracer tracer(room.scene, t);
  const Camera cam = camera_of(12);
  const V3f eye(static_cast<float>(cam.eye.x), static_cast<float>(cam.eye.y),
                static_cast<float>(cam.eye.z));
  const V3f p(0.0f, 0.0f, 3.43f), n(0, 1, 0);
  const V3f h = tracer.unshadowed_highlight(room.panel, p, n, eye);
  EXPECT_GT(luminance(h), 0.1f);
  // The tracer's own highlight at that point (nothing between it and the lamp).
  const DirectLight direct(room.scene, tracer.embree().handle(), t.light_samples);
  const Material& lacquer =
      room.scene.materials[room.scene.objects[room.panel - 1].material];
  V3f e, shaded;
  const V3f wo = (eye - p).normalized();
  direct.evaluate(p, n, e, &lacquer, &wo, &shaded);
  EXPECT_NEAR(h.x, shaded.x, 1e-5f * shaded.x);
  // The diffuse floor, the background, an id past the scene and an eye on the point.
  EXPECT_EQ(tracer.unshadowed_highlight(1, p, n, eye), V3f(0, 0, 0));
  EXPECT_EQ(tracer.unshadowed_highlight(0, p, n, eye), V3f(0, 0, 0));
  EXPECT_EQ(tracer.unshadowed_highlight(999, p, n, eye), V3f(0, 0, 0));
  EXPECT_EQ(tracer.unshadowed_highlight(room.panel, p, n, p), V3f(0, 0, 0));
}

}  // namespace
}  // namespace wt
