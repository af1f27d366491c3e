// The defaults users run, against the ground truth (issue 16): on a stretch of the
// built-in walkthrough, every frame of the default hybrid (coverage antialiasing) and of
// one-sample tracing is compared with `--mode reference` (adaptive supersampling) by the
// AQM at the reference frame's velocities. The hybrid is within the method's goal of 5 %
// of the pixels above 1 JND and strictly below one sample per pixel, derived frames
// included; the paper's filter is printed beside it.
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/run/render_run.hpp"
#include "engine/warp/pixel_flow.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

namespace wt {
namespace {

constexpr int kW = 160, kH = 120, kFirst = 100, kLast = 124;

struct Frames {
  std::vector<Plane<V3f>> color;
  std::vector<Frame> frame;  // the G-buffer as rendered
  std::vector<bool> key;
};

// The run users get: RunOptions' defaults (the command line's are the same, checked by
// RenderCli.TheCommandLinesDefaultsAreTheEngines) with the scene, size and frames set.
RunOptions default_options() {
  RunOptions o;
  o.scene = "atrium";
  o.width = kW;
  o.height = kH;
  o.frames = FrameSelection::range(kFirst, kLast);
  o.threads = 2;
  return o;
}

Frames render(const RunOptions& o) {
  Frames f;
  RunHooks hooks;
  hooks.frame = [&](const RunFrame& r) {
    f.color.push_back(r.color);
    f.frame.push_back(r.frame);
    f.key.push_back(r.stats.key);
  };
  render_walkthrough(o, hooks);
  return f;
}

Frames render(RenderMode mode, Antialiasing aa) {
  RunOptions o = default_options();
  o.mode = mode;
  o.antialiasing = aa;
  return render(o);
}

TEST(HybridAgainstTheReference, TheDefaultHybridIsWithinFivePercentAndBelowOneSample) {
  const Frames ref = render(RenderMode::Reference, Antialiasing::None);
  ASSERT_EQ(ref.color.size(), static_cast<std::size_t>(kLast - kFirst + 1));
  // Velocities from the reference frames' depth (their points projected into the
  // neighbouring cameras, as the bench's flow channels give them).
  std::vector<Plane<V2f>> velocity;
  for (std::size_t i = 0; i < ref.frame.size(); ++i) {
    const Camera* before = i > 0 ? &ref.frame[i - 1].camera : nullptr;
    const Camera* after = i + 1 < ref.frame.size() ? &ref.frame[i + 1].camera : nullptr;
    velocity.push_back(image_velocity(frame_flow(ref.frame[i].camera, ref.frame[i].depth,
                                                 before, nullptr, after, nullptr)));
  }
  AnimationQualityMetric metric(kW, kH);
  const auto shares = [&](const Frames& test, double* derived_mean) {
    double sum = 0, derived = 0;
    int n_derived = 0;
    for (std::size_t i = 0; i < ref.color.size(); ++i) {
      const double s =
          metric.compare(ref.color[i], test.color[i], velocity[i]).share_above_1jnd;
      sum += s;
      if (!test.key[i]) derived += s, ++n_derived;
    }
    if (derived_mean) *derived_mean = n_derived ? derived / n_derived : 0.0;
    return sum / static_cast<double>(ref.color.size());
  };
  double hybrid_derived = 0, paper_derived = 0;
  const Frames hybrid = render(default_options());  // the defaults, whatever they are
  const double trace = shares(render(RenderMode::Trace, Antialiasing::None), nullptr);
  const double h = shares(hybrid, &hybrid_derived);
  const double paper =
      shares(render(RenderMode::Hybrid, Antialiasing::Paper), &paper_derived);
  int derived = 0;
  for (bool k : hybrid.key) derived += k ? 0 : 1;
  std::printf(
      "  above 1 JND against the reference, frames %d-%d at %dx%d: hybrid %.2f %% "
      "(derived %.2f %%, %d frames), trace %.2f %%, hybrid with the paper's filter "
      "%.2f %% (derived %.2f %%)\n",
      kFirst, kLast, kW, kH, 100 * h, 100 * hybrid_derived, derived, 100 * trace,
      100 * paper, 100 * paper_derived);
  ASSERT_GT(derived,
            15);  // most frames are derived: the hybrid is measured, not the trace
  EXPECT_LE(h, 0.05);
  EXPECT_LE(hybrid_derived, 0.05);
  EXPECT_LT(h, trace);
  EXPECT_LT(hybrid_derived, trace);
}

}  // namespace
}  // namespace wt
