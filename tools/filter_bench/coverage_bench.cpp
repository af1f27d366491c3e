// The coverage antialiasing's detection modes side by side on frames of a scene's path
// (issue 16, 19): per mode the time of the resolve per frame (medians and minima over
// rounds that take the modes in turn, so that a slower spell of a shared machine falls on
// all of them), its primary rays, the pixels whose rooks it traced and the silhouettes it
// found, and how many pixels differ from every pixel's rooks (the reference's detection).
//   coverage_bench [--scene atrium|FILE.obj] [--scale S] [--size 640x480] [--frames 5]
//                  [--runs 5] [--threads 2]
#include "engine/filter/coverage_antialiasing.hpp"
#include "engine/run/render_run.hpp"
#include "engine/trace/tracer.hpp"
#include "io/scene_source.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

namespace {

using namespace wt;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Mode {
  Mode(const char* n, CoverageDetection d) : name(n), detection(d) {}
  const char* name;
  CoverageDetection detection;
  std::vector<double> ms, cpu_ms;                                // per frame and round
  double rays = 0, candidates = 0, probes = 0, silhouettes = 0;  // sums over frames
  long long differing = 0;  // pixels of all frames that differ from the rooks'
};

}  // namespace

int main(int argc, char** argv) {
  SceneArgs scene;
  int frames = 5, runs = 5, threads = 2;
  CLI::App app{"The coverage antialiasing's silhouette detections side by side",
               "coverage_bench"};
  add_scene_options(app, scene);
  app.add_option("--frames", frames, "frames of the path (evenly spaced)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  add_runs_option(app, runs);
  add_threads_option(app, threads);
  return run_tool(app, argc, argv, [&] {
    const ImageSize image = parse_size(scene.size);
    ObjOptions obj;
    obj.scale = scene.scale;
    const SceneSource src = load_scene(scene.scene, obj, "");
    const Walkthrough walk(src.path, 0, 1);
    TraceOptions topt;
    topt.threads = threads;
    const Tracer tracer(src.scene, topt);
    const CoverageSampler sampler = coverage_sampler(tracer);
    std::vector<Mode> modes = {{"rooks (every pixel)", CoverageDetection::Rooks},
                               {"grow (from the centres)", CoverageDetection::Grow},
                               {"probes (the default)", CoverageDetection::Probes}};
    std::printf("coverage_bench: %s, %dx%d, %d frames, %d rounds, %d threads\n",
                src.scene.name.c_str(), image.width, image.height, frames, runs, threads);
    double trace_ms = 0;
    for (int k = 0; k < frames; ++k) {
      const int f = frames > 1 ? k * (walk.frame_count() - 1) / (frames - 1) : 0;
      Frame frame(f, walk.camera(f, image.width, image.height));
      const auto t0 = Clock::now();
      tracer.trace(frame);
      trace_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      std::vector<Plane<V3f>> outs(modes.size());
      for (int r = 0; r <= runs; ++r)  // round 0 warms the caches, untimed
        for (std::size_t m = 0; m < modes.size(); ++m) {
          CoverageOptions o;
          o.detection = modes[m].detection;
          o.threads = threads;
          CoverageStats st;
          const auto w0 = Clock::now();
          const std::clock_t c0 = std::clock();
          coverage_antialias(frame, sampler, o, outs[m], &st);
          const double ms =
              std::chrono::duration<double, std::milli>(Clock::now() - w0).count();
          if (r == 0) {
            modes[m].rays += static_cast<double>(st.rays);
            modes[m].candidates += static_cast<double>(st.candidates);
            modes[m].probes += static_cast<double>(st.probes);
            modes[m].silhouettes += static_cast<double>(st.silhouette_pixels);
            continue;
          }
          modes[m].ms.push_back(ms);
          modes[m].cpu_ms.push_back(1000.0 * static_cast<double>(std::clock() - c0) /
                                    CLOCKS_PER_SEC);
        }
      for (std::size_t m = 1; m < modes.size(); ++m)
        for (std::size_t i = 0; i < outs[0].size(); ++i)
          modes[m].differing += outs[m][i] != outs[0][i] ? 1 : 0;
    }
    const double pixels = static_cast<double>(image.width) * image.height * frames;
    std::printf("a one-sample frame's trace: %.1f ms (mean)\n", trace_ms / frames);
    std::printf("%-24s %9s %9s %9s %11s %10s %10s %12s %10s\n", "detection", "ms/frame",
                "min ms", "cpu ms", "rays/pixel", "asked", "probed", "silhouettes",
                "differ");
    for (const Mode& m : modes)
      std::printf("%-24s %9.2f %9.2f %9.2f %11.3f %9.2f%% %9.2f%% %11.3f%% %10lld\n",
                  m.name, median(m.ms), *std::min_element(m.ms.begin(), m.ms.end()),
                  median(m.cpu_ms), m.rays / pixels, 100 * m.candidates / pixels,
                  100 * m.probes / pixels, 100 * m.silhouettes / pixels, m.differing);
    std::printf(
        "(asked: pixels whose four rooks the detection traced; probed: pixels given one "
        "probing rook; differ: pixels of all frames whose colour differs from the rooks' "
        "row)\n");
    return 0;
  });
}
