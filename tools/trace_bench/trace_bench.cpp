// Prints the tracer's figures for a scene: set-up, primary-ray throughput per thread
// (G-buffer only, 16-wide coherent packets), and the time of a shaded frame at one sample
// per pixel and of a reference frame, with 1 and 2 threads, as medians over frames of the
// scene's path. Usage: trace_bench [--scene atrium|cornell|FILE.obj] [--scale S]
//                                  [--size WxH] [--frames N] [--reference-frames N]
#include "engine/trace/tracer.hpp"
#include "io/scene_source.hpp"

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
  std::string scene_name = "atrium";
  double scale = 1;
  int width = 640, height = 480, frames = 5, reference_frames = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scene")
      scene_name = v;
    else if (k == "--scale")
      scale = std::atof(v.c_str());
    else if (k == "--size")
      std::sscanf(v.c_str(), "%dx%d", &width, &height);
    else if (k == "--frames")
      frames = std::atoi(v.c_str());
    else if (k == "--reference-frames")
      reference_frames = std::atoi(v.c_str());
    else {
      std::fprintf(stderr, "trace_bench: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  try {
    wt::ObjOptions obj;
    obj.scale = scale;
    const wt::SceneSource src = wt::load_scene(scene_name, obj, "");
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trace_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
