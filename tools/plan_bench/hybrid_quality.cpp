// The hybrid against ray tracing every frame, in one run (engine/run/hybrid_evaluation):
// per frame the kind, the share of pixels traced (holes, objects) and the AQM share above
// 1 JND of the hybrid frame (before antialiasing) against the trace of its camera; then
// the keyframes, the mean and maximum traced share, the mean share above 1 JND and the
// wall time per frame of each pass.
//   hybrid_quality [--scene atrium|cornell|FILE.obj] [--scale S] [--size WxH] [--frames
//   A-B]
//                  [--threads N] [--key-every N] [--split-share X] [--quiet 1]
#include "engine/run/hybrid_evaluation.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace wt;
  std::string scene_name = "atrium";
  double scale = 1;
  PlacementOptions plan;
  int width = 640, height = 480, first = 0, last = -1, threads = 2;
  bool quiet = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scene")
      scene_name = v;
    else if (k == "--scale")
      scale = std::atof(v.c_str());
    else if (k == "--size")
      std::sscanf(v.c_str(), "%dx%d", &width, &height);
    else if (k == "--frames")
      std::sscanf(v.c_str(), "%d-%d", &first, &last);
    else if (k == "--threads")
      threads = std::atoi(v.c_str());
    else if (k == "--key-every")
      plan.key_every = std::atoi(v.c_str());
    else if (k == "--split-share")
      plan.split_share = std::atof(v.c_str());
    else if (k == "--quiet")
      quiet = v == "1";
    else {
      std::fprintf(stderr, "hybrid_quality: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  try {
    RunOptions options;
    options.scene = scene_name;
    options.obj.scale = scale;
    options.width = width;
    options.height = height;
    options.first_frame = first;
    options.last_frame = last;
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
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "hybrid_quality: %s\n", ex.what());
    return 1;
  }
  return 0;
}
