// The motion-compensated filter on a stretch of the built-in atrium walkthrough
// (TARGETS.md, "Stages"): its time per frame beside a keyframe's trace in the same run,
// and what it buys against the adaptive-supersampled reference: display-referred PSNR
// (whole frame and the tiled floor, object 1), the AQM share above 1 JND (pursuit, the
// frame's own velocities) and the flicker of surface points followed along the flow, for
// the unfiltered frames, the filter and its two ablations. --sweep adds rows for other
// Gaussian widths (how the defaults were chosen, engine/filter/README.md).
// Filter times are medians of wall time, with the process's CPU time (both threads)
// beside.
//   filter_bench --help
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/filter/filter_quality.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "engine/texture/retexture.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/pixel_flow.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

namespace {

using namespace wt;
using Clock = std::chrono::steady_clock;
using Variant = FilterOptions::Variant;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Config {
  const char* name;
  FilterOptions options;
};

struct Totals {
  double psnr = 0, psnr_floor = 0, share = 0, share_floor = 0, flicker = 0;
  int n = 0, nf = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string size = "640x480", frames_text = "100-104";
  int runs = 9, threads = 2;
  bool sweep = false, time_only = false;
  CLI::App app{
      "The motion-compensated filter on a stretch of the atrium: time and quality",
      "filter_bench"};
  app.add_option("--size", size, "image size WxH")->capture_default_str();
  app.add_option("--frames", frames_text, "frames A-B")->capture_default_str();
  add_runs_option(app, runs);
  add_threads_option(app, threads);
  app.add_flag("--sweep", sweep, "rows for other Gaussian widths");
  app.add_flag("--time-only", time_only, "times only, no quality rows");
  return wt::run_tool(app, argc, argv, [&]() -> int {
    const ImageSize image = parse_size(size);
    const int width = image.width, height = image.height;
    const FrameRange range = parse_frame_range(frames_text);
    int first = range.first, last = range.last;
    const bool quality = !time_only;
    const Scene scene = make_atrium();
    const CameraPath path = atrium_path();
    last = std::min(last, path.frame_count() - 1);
    first = std::min(first, last);
    TraceOptions topt;
    topt.threads = threads;
    const Tracer tracer(scene, topt);
    std::printf(
        "filter_bench: atrium %dx%d, frames %d-%d, %d threads (tracer setup %.2f s)\n",
        width, height, first, last, threads, tracer.setup_seconds());

    // The 1-sample frames of the stretch and its 4 neighbours on each side.
    const int lo = std::max(0, first - 4),
              hi = std::min(path.frame_count() - 1, last + 5);
    std::vector<Frame> frames;
    std::vector<double> trace_ms;
    for (int f = lo; f <= hi; ++f) {
      frames.emplace_back(f, path.pose(f).camera(width, height));
      const auto t0 = Clock::now();
      tracer.trace(frames.back());
      trace_ms.push_back(ms_since(t0));
    }
    auto window = [&](int f) {
      std::vector<const Frame*> w(9, nullptr);
      for (int k = -4; k <= 4; ++k)
        if (f + k >= lo && f + k <= hi)
          w[static_cast<std::size_t>(k + 4)] =
              &frames[static_cast<std::size_t>(f + k - lo)];
      return w;
    };

    // Time per frame: the default filter, 2 threads and 1, after one warm-up run.
    FilterOptions defaults;
    defaults.threads = threads;
    defaults.antialiased_objects =
        antialiased_texture_objects(scene, topt.prefilter_textures);  // as render sets it
    FilterOptions one = defaults;
    one.threads = 1;
    FilterWorkspace ws;
    Plane<V3f> out;
    // Wall time per run; the process's CPU time (all threads) per run goes to `cpu`.
    auto time_filter = [&](const FilterOptions& o, std::vector<double>* cpu = nullptr) {
      const std::vector<const Frame*> w = window(first);
      filter_frame(w, 4, o, out, &ws);
      std::vector<double> t;
      for (int r = 0; r < runs; ++r) {
        const auto t0 = Clock::now();
        const std::clock_t c0 = std::clock();
        filter_frame(w, 4, o, out, &ws);
        t.push_back(ms_since(t0));
        if (cpu)
          cpu->push_back(1000.0 * static_cast<double>(std::clock() - c0) /
                         CLOCKS_PER_SEC);
      }
      return t;
    };
    std::vector<double> cpu_t, cpu_1;
    const std::vector<double> filter_t = time_filter(defaults, &cpu_t),
                              filter_1 = time_filter(one, &cpu_1);
    FilterOptions spatial_only = defaults;
    spatial_only.variant = Variant::SpatialOnly;
    const std::vector<double> spatial_t = time_filter(spatial_only);
    std::printf("per frame, medians:\n");
    std::printf("  %-38s %9.2f ms  (min %.2f, %d runs; cpu %.2f ms)\n",
                "motion-compensated filter", median(filter_t),
                *std::min_element(filter_t.begin(), filter_t.end()), runs, median(cpu_t));
    std::printf("  %-38s %9.2f ms  (min %.2f, %d runs; cpu %.2f ms)\n",
                "motion-compensated filter, 1 thread", median(filter_1),
                *std::min_element(filter_1.begin(), filter_1.end()), runs, median(cpu_1));
    std::printf("  %-38s %9.2f ms\n", "of which the spatial pass (spatial only)",
                median(spatial_t));
    std::printf("  %-38s %9.2f ms  (%zu frames)\n",
                "trace a keyframe (1 sample per pixel)", median(trace_ms),
                trace_ms.size());
    std::printf("  filter = 1/%.0f of a keyframe's trace; working set %.1f MiB\n",
                median(trace_ms) / median(filter_t),
                static_cast<double>(filter_working_set_bytes(width, height)) / (1 << 20));

    if (!quality) return 0;
    // Quality along the stretch.
    std::vector<Config> configs = {{"unfiltered", {}}, {"motion-compensated", defaults}};
    Config spatial{"spatial only", defaults}, axis{"time axis", defaults};
    spatial.options.variant = Variant::SpatialOnly;
    axis.options.variant = Variant::TimeAxis;
    configs.push_back(spatial);
    configs.push_back(axis);
    Config everything{"mc, patterns filtered too",
                      defaults};  // before antialiased_objects
    everything.options.antialiased_objects.clear();
    configs.push_back(everything);
    std::vector<std::string> names;
    if (sweep) {
      for (float ss : {0.3f, 0.4f, 0.5f, 0.65f, 0.8f, 1.0f})
        for (float st : {1.0f, 2.0f, 3.0f}) {
          if (ss == defaults.sigma_space && st == defaults.sigma_time) continue;
          names.push_back("mc sigma " + std::to_string(ss).substr(0, 4) + " px, " +
                          std::to_string(st).substr(0, 3) + " fr");
        }
      std::size_t k = 0;
      for (float ss : {0.3f, 0.4f, 0.5f, 0.65f, 0.8f, 1.0f})
        for (float st : {1.0f, 2.0f, 3.0f}) {
          if (ss == defaults.sigma_space && st == defaults.sigma_time) continue;
          Config c{names[k++].c_str(), defaults};
          c.options.sigma_space = ss;
          c.options.sigma_time = st;
          configs.push_back(c);
        }
    }
    std::vector<Totals> totals(configs.size());
    AnimationQualityMetric aqm(width, height);
    double ref_ms = 0;
    for (int f = first; f <= last; ++f) {
      const Frame& centre = frames[static_cast<std::size_t>(f - lo)];
      Frame reference(f, centre.camera);
      const auto t0 = Clock::now();
      tracer.trace_reference(reference);
      ref_ms += ms_since(t0);
      const Frame* prev =
          f > lo ? &frames[static_cast<std::size_t>(f - 1 - lo)] : nullptr;
      const Frame* next =
          f < hi ? &frames[static_cast<std::size_t>(f + 1 - lo)] : nullptr;
      const FrameFlow flow =
          frame_flow(centre.camera, centre.depth, prev ? &prev->camera : nullptr,
                     prev ? &prev->depth : nullptr, next ? &next->camera : nullptr,
                     next ? &next->depth : nullptr);
      const Plane<V2f> velocity = image_velocity(flow);
      Plane<std::uint8_t> floor(width, height, 0);
      for (std::size_t i = 0; i < floor.size(); ++i)
        floor[i] = centre.id[i] == 1 && reference.id[i] == 1;
      for (std::size_t c = 0; c < configs.size(); ++c) {
        const bool raw = c == 0;
        const Plane<V3f> img =
            raw ? centre.color : filter_frame(window(f), 4, configs[c].options);
        const AqmResult r = aqm.compare(reference.color, img, velocity);
        Totals& t = totals[c];
        t.psnr += display_psnr(reference.color, img, nullptr);
        t.psnr_floor += display_psnr(reference.color, img, &floor);
        t.share += r.share_above_1jnd;
        t.share_floor += share_at_least(r.probability, 0.75f, &floor);
        ++t.n;
        if (next && f + 1 <= hi) {
          const Plane<V3f> img_next =
              raw ? next->color : filter_frame(window(f + 1), 4, configs[c].options);
          t.flicker += flicker(img, img_next, flow.forward, &floor);
          ++t.nf;
        }
      }
    }
    std::printf("reference (adaptive supersampling): %.0f ms per frame\n",
                ref_ms / (last - first + 1));
    std::printf("quality against the reference, means over frames %d-%d:\n", first, last);
    std::printf("  %-28s %9s %9s %9s %9s %9s\n", "variant", "psnr_db", "floor_db",
                "jnd_%", "floor_jnd%", "flicker");
    for (std::size_t c = 0; c < configs.size(); ++c) {
      const Totals& t = totals[c];
      std::printf("  %-28s %9.2f %9.2f %9.2f %9.2f %9.4f\n", configs[c].name,
                  t.psnr / t.n, t.psnr_floor / t.n, 100 * t.share / t.n,
                  100 * t.share_floor / t.n, t.nf ? t.flicker / t.nf : 0.0);
    }
    const Totals &u = totals[0], &m = totals[1];
    std::printf(
        "gain of the filter: PSNR %+.2f dB (floor %+.2f dB), share above 1 JND %+.2f "
        "points, flicker %.0f %% less\n",
        (m.psnr - u.psnr) / m.n, (m.psnr_floor - u.psnr_floor) / m.n,
        100 * (m.share - u.share) / m.n,
        u.flicker > 0 ? 100 * (1 - m.flicker / u.flicker) : 0.0);
    return 0;
  });
}
