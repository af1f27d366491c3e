// Prints the warp stage's cost per frame on the atrium, with a keyframe's full trace in
// the same run for comparison (TARGETS.md, "Stages"): warp of one keyframe, blend of two
// warps, pixel flow, hole tracing, the trace, a whole derived frame, and its PNG write.
// Medians of several runs.
//   warp_bench --help
#include "engine/frame/display.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/stream/keyframe_stage.hpp"
#include "engine/stream/visibility_probe.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/util/error.hpp"
#include "engine/warp/blend.hpp"
#include "engine/warp/forward_warp.hpp"
#include "engine/warp/pixel_flow.hpp"
#include "io/png_io.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace wt;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

template <class F>
std::vector<double> time_runs(int runs, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(ms_since(t0));
  }
  return t;
}

void row(const char* name, const std::vector<double>& t, const char* note = "") {
  std::printf("  %-34s %9.2f ms  (min %.2f, %zu runs)%s\n", name, median(t),
              *std::min_element(t.begin(), t.end()), t.size(), note);
}

}  // namespace

int main(int argc, char** argv) {
  std::string size = "640x480";
  std::vector<int> keys = {100, 108};
  int runs = 15, threads = 2;
  CLI::App app{"The warp stage's cost per frame on the atrium beside a keyframe's trace",
               "warp_bench"};
  app.add_option("--size", size, "image size WxH")->capture_default_str();
  app.add_option("--keys", keys, "the two keyframes A B (B > A + 1)")
      ->expected(2)
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  bool middle_coverage = false;
  app.add_flag("--middle-coverage", middle_coverage,
               "instead: the share of each derived frame's traced pixels that the "
               "segment's middle frame sees (what its holes could supply)");
  add_runs_option(app, runs);
  add_threads_option(app, threads);
  return wt::run_tool(app, argc, argv, [&]() -> int {
    const ImageSize image = parse_size(size);
    const int width = image.width, height = image.height;
    const int key_a = keys[0], key_b = keys[1];
    if (key_b <= key_a + 1) throw UsageError("--keys A B: B must be above A + 1");
    const Scene scene = make_atrium();
    const CameraPath path = atrium_path();
    TraceOptions topt;
    topt.threads = threads;
    const Tracer tracer(scene, topt);
    const int mid = key_a + (key_b - key_a) / 2;
    if (middle_coverage) {
      // How much of a segment's hole tracing its middle frame could supply: for every
      // frame between the keyframes, the pixels deriving it traces (holes and the
      // visibility probes' finds; no re-traced objects) and how many of their points the
      // middle frame sees (projected into its full trace: the same surface within 2 % of
      // the depth). A point neither keyframe saw is, where the middle frame sees it, one
      // of the middle frame's own traced holes: an upper bound of what those pixels, kept
      // and warped as a third source, would save.
      Frame ka(key_a, path.pose(key_a).camera(width, height)),
          kb(key_b, path.pose(key_b).camera(width, height)),
          km(mid, path.pose(mid).camera(width, height));
      tracer.trace(ka);
      tracer.trace(kb);
      tracer.trace(km);
      double traced_all = 0, seen_all = 0;
      for (int f = key_a + 1; f < key_b; ++f) {
        const Frame d =
            derive_frame(f, path.pose(f).camera(width, height), ka, kb, tracer);
        std::size_t traced = 0, seen = 0;
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x) {
            if (!d.traced(x, y)) continue;
            ++traced;
            const float z = d.depth(x, y);
            if (f == mid) ++seen;
            if (f == mid || !(z < std::numeric_limits<float>::infinity())) continue;
            double zm = 0;
            const V2d q = km.camera.project(d.camera.unproject(x + 0.5, y + 0.5, z), &zm);
            const int qx = static_cast<int>(std::floor(q.x)),
                      qy = static_cast<int>(std::floor(q.y));
            if (!(zm > 0) || qx < 0 || qy < 0 || qx >= width || qy >= height) continue;
            if (std::abs(km.depth(qx, qy) - zm) <= 0.02 * zm) ++seen;
          }
        traced_all += static_cast<double>(traced);
        seen_all += static_cast<double>(seen);
        std::printf(
            "frame %d: %zu pixels traced (%.2f %%), %.1f %% of them seen by frame %d\n",
            f, traced, 100.0 * static_cast<double>(traced) / (width * height),
            traced ? 100.0 * static_cast<double>(seen) / static_cast<double>(traced)
                   : 0.0,
            mid);
      }
      std::printf(
          "segment %d-%d: %.3f frames' worth of traced pixels, %.1f %% of them seen by "
          "frame %d\n",
          key_a, key_b, traced_all / (width * height),
          100.0 * seen_all / std::max(traced_all, 1.0), mid);
      return 0;
    }
    std::printf(
        "warp_bench: atrium %dx%d, keyframes %d and %d, frame %d, %d threads (tracer "
        "setup %.2f s)\n",
        width, height, key_a, key_b, mid, threads, tracer.setup_seconds());

    Frame a(key_a, path.pose(key_a).camera(width, height)),
        b(key_b, path.pose(key_b).camera(width, height));
    const Camera cam = path.pose(mid).camera(width, height),
                 next = path.pose(mid + 1).camera(width, height),
                 prev = path.pose(mid - 1).camera(width, height);
    const int trace_runs = std::max(1, std::min(runs, 3));
    const std::vector<double> trace = time_runs(trace_runs, [&] { tracer.trace(a); });
    // Once more, as the keyframe stage traces them: with the diffuse hits of their mirror
    // and glass rays kept (Frame::reflections), for the derived frame's rows below.
    SecondaryHits hits_a, hits_b;
    tracer.trace(a, &hits_a, keyframe_reflections_cap(width, height));
    tracer.trace(b, &hits_b, keyframe_reflections_cap(width, height));
    const std::size_t kept = hits_a.size() + hits_b.size();
    const auto reflections_a =
        std::make_shared<const KeyframeReflections>(std::move(hits_a));
    const auto reflections_b =
        std::make_shared<const KeyframeReflections>(std::move(hits_b));

    WarpOptions wopt;
    wopt.threads = threads;
    WarpOptions one = wopt;
    one.threads = 1;
    BlendOptions bopt;
    bopt.threads = threads;
    FlowOptions fopt;
    fopt.threads = threads;
    FlowOptions fone = fopt;
    fone.threads = 1;
    const double t = static_cast<double>(mid - key_a) / (key_b - key_a);

    WarpWorkspace ws;
    WarpedImage wa, wb;
    Frame derived(mid, cam), traced_holes(mid, cam), out(mid, cam);
    Plane<std::uint8_t> holes;
    PixelFlow flow;
    FrameFlow both;
    DeriveWorkspace dws;
    DeriveStats dstats;
    // Each stage several times in a row after one warm-up run (its data then sits in the
    // caches), then the warp once more with the caches flushed in between, as after
    // other stages of a pipeline.
    auto stage = [&](auto&& f) {
      f();
      return time_runs(runs, f);
    };
    warp(b, cam, wb, wopt, &ws);
    const std::vector<double> warp_t = stage([&] { warp(a, cam, wa, wopt, &ws); });
    const std::vector<double> warp_1 = stage([&] { warp(a, cam, wa, one, &ws); });
    std::vector<char> flush(96u << 20);
    std::vector<double> warp_cold;
    for (int r = 0; r < runs; ++r) {
      for (std::size_t k = 0; k < flush.size(); k += 64)
        flush[k] = static_cast<char>(k + static_cast<std::size_t>(r));
      const auto t0 = Clock::now();
      warp(a, cam, wa, wopt, &ws);
      warp_cold.push_back(ms_since(t0));
    }
    const std::vector<double> blend_t =
        stage([&] { holes = blend(wa, wb, t, derived, bopt); });
    const std::vector<double> holes_t = stage([&] {
      traced_holes = derived;
      tracer.trace_masked(traced_holes, holes);
    });
    const std::vector<double> flow_t =
        stage([&] { pixel_flow(cam, traced_holes.depth, next, &b.depth, flow, fopt); });
    const std::vector<double> flow_1 =
        stage([&] { pixel_flow(cam, traced_holes.depth, next, &b.depth, flow, fone); });
    // Both neighbours, as a frame carries them (no visibility test: their depths do not
    // exist here).
    const std::vector<double> both_t = stage([&] {
      pixel_flow(cam, traced_holes.depth, prev, nullptr, both.backward, fopt);
      pixel_flow(cam, traced_holes.depth, next, nullptr, both.forward, fopt);
    });
    // A derived frame as the hybrid makes it: the keyframes' shading planes made once (as
    // the keyframe stage makes them; without them every warp re-textures its keyframe),
    // then with the mirror and glass re-traced, their rays' diffuse hits shaded by the
    // tracer or taken from the keyframes.
    const WarpOptions retex = retexturing_warp(tracer, wopt);
    warp_shading(a, retex, a.shading);
    warp_shading(b, retex, b.shading);
    const std::vector<double> derive_t = stage([&] {
      derive_frame(a, b, tracer, out, DeriveOptions{wopt, bopt, {}, {}}, &dstats, &dws);
    });
    // derive_frame's parts beyond the warps and the blend: the two re-texturing warps
    // (the shading planes given), the pattern evaluated anew at every patterned pixel of
    // the blended frame (on a copy of its shading, so that every run starts from the same
    // values), and the visibility probes.
    WarpOptions carry = retex;
    carry.remodulate = false;  // as derive_frame: the albedo applied after the blend
    const std::vector<double> warp_retex_t = stage([&] {
      warp(a, cam, wa, carry, &ws);
      warp(b, cam, wb, carry, &ws);
    });
    Frame shaded = derived;
    const std::vector<double> albedo_t = stage([&] {
      shaded.color = derived.color;
      apply_albedo(shaded.color, cam, derived.depth, derived.normal, derived.id, retex,
                   &holes);
    });
    const std::vector<double> copy_t = stage([&] { shaded.color = derived.color; });
    Plane<std::uint8_t> probe_mask;
    VisibilityProbeWorkspace pws;
    const std::vector<double> probe_t = stage([&] {
      probe_mask = holes;
      probe_visibility(
          derived,
          [&tracer](const Camera& c, std::span<const V2d> p, std::span<PrimaryHit> h) {
            tracer.intersect(c, p, h);
          },
          VisibilityProbeOptions{}, probe_mask, nullptr, &pws);
    });
    DeriveOptions hybrid{wopt, bopt, {}, {}};
    for (std::uint32_t id = 1; id <= scene.objects.size(); ++id)
      if (is_view_dependent(scene.materials[scene.objects[id - 1].material].kind))
        hybrid.retrace_objects.push_back(id);
    // Their hits shaded, taken from the keyframes' pixels, and from their pixels and
    // their reflections.
    std::vector<double> retrace_t[3];
    DeriveStats retrace_stats[3];
    for (int k = 0; k < 3; ++k) {
      hybrid.keyframe_shading = k >= 1;
      a.reflections = k == 2 ? reflections_a : nullptr;
      b.reflections = k == 2 ? reflections_b : nullptr;
      retrace_t[k] = stage(
          [&] { derive_frame(a, b, tracer, out, hybrid, &retrace_stats[k], &dws); });
    }
    // The output stage's share: that frame written as an 8-bit PNG (into a temporary
    // file), and its sRGB encoding alone, by the table write_png uses and by the formula
    // the table reproduces bit for bit.
    const std::string png =
        (std::filesystem::temp_directory_path() / "warp_bench_frame.png").string();
    const std::vector<double> png_t = stage([&] { write_png(png, out.color); });
    std::filesystem::remove(png);
    std::vector<unsigned char> codes(3 * out.color.size());
    const std::vector<double> formula_t = stage([&] {
      for (std::size_t i = 0; i < codes.size(); ++i)
        codes[i] = static_cast<unsigned char>(
            Srgb8::exact(display_value(out.color[i / 3][static_cast<int>(i % 3)], 1.0f)));
    });
    const Srgb8& srgb8 = Srgb8::table();
    const std::vector<double> table_t = stage([&] {
      for (std::size_t i = 0; i < codes.size(); ++i)
        codes[i] = static_cast<unsigned char>(
            srgb8.code(display_value(out.color[i / 3][static_cast<int>(i % 3)], 1.0f)));
    });
    std::size_t hole_count = 0;
    for (std::size_t i = 0; i < holes.size(); ++i) hole_count += holes[i];

    const double n = static_cast<double>(holes.size());
    char note[128];
    std::snprintf(note, sizeof note, "  %zu holes (%.3f %%)", hole_count,
                  100.0 * static_cast<double>(hole_count) / n);
    std::printf("per frame, medians:\n");
    row("warp one keyframe", warp_t);
    row("warp one keyframe, 1 thread", warp_1);
    row("warp one keyframe, caches flushed", warp_cold);
    row("blend two warps", blend_t);
    row("pixel flow, one neighbour", flow_t);
    row("pixel flow, one neighbour, 1 thread", flow_1);
    row("pixel flow, both neighbours", both_t);
    row("trace the holes (and copy the frame)", holes_t, note);
    row("trace a keyframe", trace);
    row("derive a frame (2 warps, blend, holes)", derive_t);
    row("... its 2 warps, re-texturing", warp_retex_t);
    row("... the albedo of patterned pixels", albedo_t, "  (and a copy of the colour)");
    row("... a copy of the colour", copy_t);
    row("... the visibility probes", probe_t);
    const char* retrace_rows[3] = {"... + mirror, glass; hits shaded",
                                   "... + mirror, glass; keyframes' pixels",
                                   "... + mirror, glass; + their reflections"};
    for (int k = 0; k < 3; ++k) {
      const DeriveStats& s = retrace_stats[k];
      std::snprintf(
          note, sizeof note, "  %zu px traced, %llu diffuse hits, %.0f %% found",
          s.traced, static_cast<unsigned long long>(s.secondary_hits),
          100.0 * static_cast<double>(s.secondary_hits_from_keyframes) /
              static_cast<double>(std::max<std::uint64_t>(s.secondary_hits, 1)));
      row(retrace_rows[k], retrace_t[k], note);
    }
    std::printf(
        "(the keyframes' reflections: %zu diffuse hits kept, %.1f MiB)\n", kept,
        static_cast<double>(reflections_a->bytes() + reflections_b->bytes()) / (1 << 20));
    row("write the frame as an 8-bit PNG", png_t);
    row("... its sRGB encoding, the formula", formula_t);
    row("... its sRGB encoding, the table", table_t);
    std::printf(
        "(warp: %d threads; 1 thread: the same work on one; all results are identical "
        "for any count)\n",
        threads);
    const double derived_no_holes = 2 * median(warp_t) + median(blend_t);
    std::printf(
        "derived frame without hole tracing (2 warps + blend): %.2f ms = 1/%.0f of a "
        "keyframe's trace\n",
        derived_no_holes, median(trace) / derived_no_holes);
    return 0;
  });
}
