// The paper's Figure 3b for a walkthrough: per initial segment, the AQM's share of pixels
// above 1 JND between the two warps of the middle frame (masked as the hybrid masks it),
// with smooth pursuit, without eye tracking, and with the flow x3 (no tracking, the
// animation played 3x faster), the mean Pixel Flow speed at the middle frame in deg/s,
// and, for the segments the pursuit decision splits, the shares of the two halves'
// middle frames (after splitting).
//   segment_figure --help
// --plain-warp: the warps carry colour as it is (no re-texturing), for comparison.
// --diagnose DIR: also traces each middle frame and prints the share above 1 JND of each
// warp against it (what the warps get wrong, not only where they disagree), and writes
// the two warps, the trace and the probability map of the middle frame as EXR into DIR.
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/plan/key_spacing.hpp"
#include "engine/plan/segment_analysis.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/forward_warp.hpp"
#include "engine/warp/pixel_flow.hpp"
#include "io/exr_io.hpp"
#include "io/png_io.hpp"
#include "io/scene_source.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

namespace {
using namespace wt;

struct Run {
  const Walkthrough& walk;
  const Tracer& tracer;
  int width, height;
  std::map<int, Frame> keys;

  const Frame& key(int f) {
    auto it = keys.find(f);
    if (it != keys.end()) return it->second;
    Frame k(f, walk.camera(f, width, height));
    tracer.trace(k);
    return keys.emplace(f, std::move(k)).first->second;
  }
  Camera camera(int f) const { return walk.camera(f, width, height); }

  SegmentAnalysis analyse(const Segment& s, AnimationQualityMetric& metric,
                          const PlacementOptions& plan) {
    const int m = s.middle();
    const Camera before = camera(m - 1), after = camera(m + 1);
    return analyse_segment(s, key(s.a), key(s.b), camera(m), m > 0 ? &before : nullptr,
                           m + 1 < walk.frame_count() ? &after : nullptr, metric, plan);
  }
};

// The mean image speed of frame m (its traced depth projected into m - 1 and m + 1),
// deg/s.
double mean_speed(Run& run, const Frame& traced_m, const ViewingConditions& v) {
  const int m = traced_m.index;
  const Camera before = run.camera(m - 1), after = run.camera(m + 1);
  const FrameFlow flow =
      frame_flow(traced_m.camera, traced_m.depth, m > 0 ? &before : nullptr, nullptr,
                 m + 1 < run.walk.frame_count() ? &after : nullptr, nullptr);
  const Plane<V2f> vel = image_velocity(flow);
  double sum = 0;
  for (std::size_t i = 0; i < vel.size(); ++i) sum += std::hypot(vel[i].x, vel[i].y);
  return sum / static_cast<double>(vel.size()) * v.fps / v.ppd;
}

// A warp with its uncovered pixels taken from `fill` (as the analysis fills them).
Frame filled_warp(const Frame& key, const Frame& target, const Frame& fill,
                  const WarpOptions& options) {
  const WarpedImage w = warp(key, target.camera, options);
  Frame out = target;
  for (std::size_t i = 0; i < out.color.size(); ++i)
    out.color[i] = w.covered[i] ? w.color[i] : fill.color[i];
  return out;
}

// Pixels whose 3x3 neighbourhood holds another object or a depth step over 5 %, dilated.
Plane<std::uint8_t> edge_mask(const Frame& f, int radius) {
  const int w = f.width(), h = f.height();
  Plane<std::uint8_t> e(w, h), out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
          const float d0 = f.depth(x, y), d1 = f.depth(nx, ny);
          if (f.id(nx, ny) != f.id(x, y) || std::abs(d1 - d0) > 0.05f * std::min(d0, d1))
            e(x, y) = 1;
        }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (e(x, y))
        for (int dy = -radius; dy <= radius; ++dy)
          for (int dx = -radius; dx <= radius; ++dx)
            out(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1)) = 1;
  return out;
}

void write_probability(const std::string& path, const Frame& like,
                       const Plane<float>& p) {
  Frame f = like;
  for (std::size_t i = 0; i < f.color.size(); ++i) f.color[i] = V3f(p[i], p[i], p[i]);
  write_exr(path + ".exr", f);
  write_png(path + ".png", f.color);
}
}  // namespace

int main(int argc, char** argv) {
  SceneArgs scene;
  std::string diagnose;
  bool plain_warp = false;
  int key_every = 25, segments = 1 << 30;
  CLI::App app{
      "The paper's Figure 3b: per initial segment, the AQM between its two warps",
      "segment_figure"};
  add_scene_options(app, scene);
  app.add_option("--key-every", key_every, "initial keyframe spacing")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--segments", segments, "at most this many segments")
      ->check(CLI::Range(1, 1 << 30));
  app.add_option(
      "--diagnose", diagnose,
      "trace each middle frame, and write the warps, the trace and the map into "
      "this folder");
  app.add_flag("--plain-warp", plain_warp,
               "warps carry colour as it is (no re-texturing)");
  return run_tool(app, argc, argv, [&]() -> int {
    const ImageSize image = parse_size(scene.size);
    const int width = image.width, height = image.height;
    ObjOptions obj;
    obj.scale = scene.scale;
    SceneSource src = load_scene(scene.scene, obj, "");
    const Walkthrough walk(src.path, 0, 1);
    const Tracer tracer(src.scene, TraceOptions{});
    const KeySpacing spacing(walk.frame_count(), key_every);
    ViewingConditions pursuit, none, fast;
    none.tracking = fast.tracking = Tracking::None;
    fast.fps = 3 * none.fps;  // the flow x3 in deg/s: the animation shown 3x faster
    AnimationQualityMetric metric_pursuit(width, height, pursuit),
        metric_none(width, height, none), metric_fast(width, height, fast);
    PlacementOptions plan;
    if (!plain_warp) plan.warp = retexturing_warp(tracer);
    Run run{walk, tracer, width, height, {}};
    std::printf(
        "scene %s, %dx%d, --key-every %d; share of unmasked pixels above 1 JND at each "
        "middle frame, %%\n",
        src.scene.name.c_str(), width, height, key_every);
    std::printf(
        "segment    middle  pursuit  no_tracking  flow_x3  speed_deg_s  holes_%%  "
        "objects  split  after_split (halves)%s\n",
        diagnose.empty() ? "" : "  warp_a_vs_trace  warp_b_vs_trace");
    const std::vector<int> keyframes = spacing.keyframes();
    for (std::size_t k = 0; k + 1 < keyframes.size() && static_cast<int>(k) < segments;
         ++k) {
      const Segment s{keyframes[k], keyframes[k + 1]};
      if (s.b - s.a < 2) continue;
      for (auto it = run.keys.begin(); it != run.keys.end();)
        it = it->first < s.a ? run.keys.erase(it) : std::next(it);
      const SegmentAnalysis p = run.analyse(s, metric_pursuit, plan);
      const SegmentAnalysis n = run.analyse(s, metric_none, plan);
      const SegmentAnalysis f = run.analyse(s, metric_fast, plan);
      Frame traced_m(s.middle(), run.camera(s.middle()));
      tracer.trace(traced_m);
      std::string after = "-";
      if (p.split) {
        const SegmentAnalysis left =
            run.analyse(Segment{s.a, s.middle()}, metric_pursuit, plan);
        const SegmentAnalysis right =
            run.analyse(Segment{s.middle(), s.b}, metric_pursuit, plan);
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.2f (%.2f %.2f)",
                      50 * (left.share_above_1jnd + right.share_above_1jnd),
                      100 * left.share_above_1jnd, 100 * right.share_above_1jnd);
        after = buf;
      }
      std::printf("%3d-%-3d  %6d  %7.2f  %11.2f  %7.2f  %11.2f  %7.3f  %7zu  %5s  %s",
                  s.a, s.b, s.middle(), 100 * p.share_above_1jnd,
                  100 * n.share_above_1jnd, 100 * f.share_above_1jnd,
                  mean_speed(run, traced_m, pursuit), 100 * p.hole_share,
                  p.retrace_objects.size(), p.split ? "yes" : "no", after.c_str());
      if (!diagnose.empty()) {
        const Frame wa = filled_warp(run.key(s.a), traced_m, traced_m, plan.warp),
                    wb = filled_warp(run.key(s.b), traced_m, traced_m, plan.warp);
        const Plane<V2f> vel = [&] {
          const Camera before = run.camera(s.middle() - 1),
                       after_c = run.camera(s.middle() + 1);
          return image_velocity(frame_flow(traced_m.camera, traced_m.depth, &before,
                                           nullptr, &after_c, nullptr));
        }();
        const AqmResult ra = metric_pursuit.compare(traced_m.color, wa.color, vel);
        const AqmResult rb = metric_pursuit.compare(traced_m.color, wb.color, vel);
        const AqmResult rab = metric_pursuit.compare(wa.color, wb.color, vel);
        std::printf("  %15.2f  %15.2f", 100 * ra.share_above_1jnd,
                    100 * rb.share_above_1jnd);
        for (int r : {0, 2, 4}) {
          const Plane<std::uint8_t> edges = edge_mask(traced_m, r);
          std::size_t count = 0, above = 0, above_ab = 0, e = 0;
          for (std::size_t i = 0; i < edges.size(); ++i) {
            if (edges[i]) {
              ++e;
              continue;
            }
            ++count;
            above += ra.probability[i] >= 0.75f;
            above_ab += rab.probability[i] >= 0.75f;
          }
          std::printf("  [edges r%d %.1f%%: a-vs-trace off edges %.2f, a-vs-b %.2f]", r,
                      100.0 * double(e) / double(edges.size()),
                      100.0 * double(above) / double(std::max<std::size_t>(count, 1)),
                      100.0 * double(above_ab) / double(std::max<std::size_t>(count, 1)));
        }
        {
          std::map<std::uint32_t, std::pair<std::size_t, std::size_t>>
              per_object;  // pixels, above 1 JND (a vs b)
          for (std::size_t i = 0; i < rab.probability.size(); ++i) {
            auto& c = per_object[traced_m.id[i]];
            ++c.first;
            c.second += rab.probability[i] >= 0.75f;
          }
          std::vector<std::pair<std::size_t, std::uint32_t>> order;
          for (const auto& [id, c] : per_object) order.emplace_back(c.second, id);
          std::sort(order.rbegin(), order.rend());
          std::printf("\n    objects by pixels above 1 JND (a vs b):");
          for (std::size_t j = 0; j < std::min<std::size_t>(6, order.size()); ++j) {
            const std::uint32_t id = order[j].second;
            const std::string name =
                id == 0 ? "background" : tracer.scene().objects[id - 1].name;
            std::printf(" %s %zu/%zu;", name.c_str(), per_object[id].second,
                        per_object[id].first);
          }
        }
        const std::string stem = diagnose + "/m" + std::to_string(s.middle());
        write_exr(stem + "_trace.exr", traced_m);
        write_exr(stem + "_warp_a.exr", wa);
        write_exr(stem + "_warp_b.exr", wb);
        write_png(stem + "_trace.png", traced_m.color);
        write_png(stem + "_warp_a.png", wa.color);
        write_png(stem + "_warp_b.png", wb.color);
        write_probability(stem + "_p_a_b", traced_m, rab.probability);
        write_probability(stem + "_p_trace_a", traced_m, ra.probability);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
    return 0;
  });
}
