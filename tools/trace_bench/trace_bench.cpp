// Prints the tracer's figures for a scene: set-up, primary-ray throughput per thread
// (G-buffer only, 16-wide coherent packets), and the time of a shaded frame at one sample
// per pixel and of a reference frame, with 1 and 2 threads, as medians over frames of the
// scene's path. Options: trace_bench --help.
#include "engine/trace/tracer.hpp"
#include "io/scene_source.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {
using clock_type = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  wt::SceneArgs scene;
  int frames = 5, reference_frames = 2;
  CLI::App app{
      "Tracer figures: set-up, primary rays per thread, shaded and reference frames",
      "trace_bench"};
  wt::add_scene_options(app, scene);
  app.add_option("--frames", frames, "frames of the path timed (evenly spaced)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--reference-frames", reference_frames,
                 "of those, reference frames timed")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  return wt::run_tool(app, argc, argv, [&] {
    const wt::ImageSize image = wt::parse_size(scene.size);
    const int width = image.width, height = image.height;
    wt::ObjOptions obj;
    obj.scale = scene.scale;
    const wt::SceneSource src = wt::load_scene(scene.scene, obj, "");
    const wt::Walkthrough walk(src.path, 0, 1);
    std::printf("scene %s: %zu triangles, %zu objects, %dx%d, %d frames of %d\n",
                src.scene.name.c_str(), src.scene.triangle_count(),
                src.scene.objects.size(), width, height, frames, walk.frame_count());
    for (int threads : {1, 2}) {
      wt::TraceOptions opt;
      opt.threads = threads;
      const wt::Tracer tracer(src.scene, opt);
      std::vector<double> gbuffer, shaded, reference;
      double rays = 0, ref_rays = 0;
      for (int k = 0; k < frames; ++k) {
        const int f = frames > 1 ? k * (walk.frame_count() - 1) / (frames - 1) : 0;
        wt::Frame frame(f, walk.camera(f, width, height));
        auto t0 = clock_type::now();
        const wt::TraceStats g = tracer.trace_gbuffer(frame);
        gbuffer.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
        rays = static_cast<double>(g.primary_rays);
        t0 = clock_type::now();
        tracer.trace(frame);
        shaded.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
        if (k < reference_frames) {
          t0 = clock_type::now();
          ref_rays = static_cast<double>(tracer.trace_reference(frame).primary_rays);
          reference.push_back(
              std::chrono::duration<double>(clock_type::now() - t0).count());
        }
      }
      std::printf(
          "threads %d: set-up %.2f s; primary rays %.1f M rays/s per thread; trace %.3f "
          "s/frame; "
          "reference %.3f s/frame (%.1f primary samples per pixel)\n",
          threads, tracer.setup_seconds(), rays / median(gbuffer) / threads * 1e-6,
          median(shaded), median(reference),
          ref_rays / (width * static_cast<double>(height)));
    }
    return 0;
  });
}
