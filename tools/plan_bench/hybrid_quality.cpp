// The hybrid against ray tracing every frame, in one run (engine/run/hybrid_evaluation):
// per frame the kind, the share of pixels traced (holes, objects) and the AQM share above
// 1 JND of the hybrid frame (before antialiasing) against the trace of its camera; then
// the keyframes, the mean and maximum traced share, the mean share above 1 JND and the
// wall time per frame of each pass.
//   hybrid_quality --help
#include "engine/run/hybrid_evaluation.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace wt;
  SceneArgs scene;
  std::string frames_text;
  PlacementOptions plan;
  int threads = 2;
  bool quiet = false;
  CLI::App app{"The hybrid against ray tracing every frame, in one run",
               "hybrid_quality"};
  add_scene_options(app, scene);
  app.add_option("--frames", frames_text, "frames A-B (default: all)");
  add_threads_option(app, threads);
  app.add_option("--key-every", plan.key_every, "initial keyframe spacing")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--split-share", plan.split_share, "split above this share above 1 JND")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0))
      ->check(finite_number());
  app.add_flag("--quiet", quiet, "no per-frame table");
  return run_tool(app, argc, argv, [&]() -> int {
    const ImageSize image = parse_size(scene.size);
    const int width = image.width, height = image.height;
    FrameRange range;
    if (!frames_text.empty()) range = parse_frame_range(frames_text);
    int first = range.first, last = range.last;
    RunOptions options;
    options.scene = scene.scene;
    options.obj.scale = scene.scale;
    options.width = width;
    options.height = height;
    if (last >= 0) options.frames = FrameSelection::range(first, last);
    options.threads = threads;
    options.key_every = plan.key_every;
    options.placement = plan;
    options.antialiasing = Antialiasing::None;  // the frames before antialiasing
    const HybridEvaluation e = evaluate_hybrid(options, threads == 1 ? 1 : 2);
    if (!e.frames.empty()) {
      first = e.frames.front().frame;
      last = e.frames.back().frame;
    }
    if (!quiet) {
      std::printf("frame  kind     traced_%%  holes_%%  objects_%%  above_1jnd_%%\n");
      for (const FrameComparison& f : e.frames)
        std::printf("%5d  %-7s  %8.2f  %7.3f  %9.2f  %12.2f\n", f.frame,
                    f.key ? "key" : "derived", 100 * f.traced_share, 100 * f.hole_share,
                    100 * f.object_share, 100 * f.above_1jnd);
    }
    const double frames = static_cast<double>(e.frames.size());
    std::printf(
        "%s %dx%d, frames %d-%d, %d threads, --split-share %.2f: %d keyframes, %d "
        "derived\n",
        e.scene_name.c_str(), width, height, first, last, threads, plan.split_share,
        e.keyframes(), static_cast<int>(e.frames.size()) - e.keyframes());
    std::printf("traced share per frame: mean %.2f %%, max %.2f %%\n",
                100 * e.mean_traced_share(), 100 * e.max_traced_share());
    std::printf(
        "AQM vs trace, share above 1 JND: mean %.2f %% over all frames, %.2f %% over "
        "derived frames\n",
        100 * e.mean_above_1jnd(), 100 * e.mean_above_1jnd_derived());
    std::printf("wall per frame: hybrid %.3f s, trace %.3f s (hybrid / trace %.2f)\n",
                e.hybrid_seconds / frames, e.trace_seconds / frames,
                e.hybrid_seconds / e.trace_seconds);
    return 0;
  });
}
