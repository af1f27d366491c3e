#include "tools/walkthrough/bench_command.hpp"

#include "engine/aqm/viewing_conditions.hpp"
#include "engine/util/error.hpp"
#include "io/atomic_file.hpp"
#include "io/output_pattern.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/walkthrough/bench_child.hpp"
#include "tools/walkthrough/bench_quality.hpp"
#include "tools/walkthrough/bench_report.hpp"
#include "tools/walkthrough/bench_stats.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace wt {

namespace {

namespace fs = std::filesystem;

// DIR/<mode>/run.json: what a child was given and what it took, so that a later bench
// can reuse its frames (the reference) with their time.
void write_run_record(const fs::path& mode_dir, const nlohmann::json& walkthrough,
                      const std::vector<std::string>& options, const ChildRun& run) {
  const nlohmann::json j = {{"walkthrough", walkthrough},
                            {"options", options},
                            {"wall_seconds", run.wall_seconds},
                            {"cpu_seconds", run.cpu_seconds},
                            {"peak_rss_bytes", run.peak_rss_bytes}};
  const std::string path = (mode_dir / "run.json").string();
  std::ofstream out(path);
  out << j.dump(1) << '\n';
  if (!out) throw Error("'" + path + "': cannot write");
}

ChildRun read_run_record(const fs::path& mode_dir, const nlohmann::json& walkthrough) {
  const std::string path = (mode_dir / "run.json").string();
  std::ifstream in(path);
  if (!in)
    throw Error("--reuse-reference: '" + path + "' is missing (a bench's folder?)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error("--reuse-reference: '" + path + "': " + e.what());
  }
  if (!j.contains("walkthrough") || j["walkthrough"] != walkthrough)
    throw Error("--reuse-reference: '" + path + "' is of another walkthrough (" +
                (j.contains("walkthrough") ? j["walkthrough"].dump() : "none") +
                "; this bench: " + walkthrough.dump() + ")");
  ChildRun r;
  r.exit_status = 0;
  r.wall_seconds = j.value("wall_seconds", 0.0);
  r.cpu_seconds = j.value("cpu_seconds", 0.0);
  r.peak_rss_bytes = j.value("peak_rss_bytes", 0.0);
  return r;
}

struct BenchSettings {
  std::string scene = "atrium", up = "y", frames = "0-49", size = "640x480", out;
  double scale = 1, fps = 30;
  int threads = 0, key_every = 25;
  std::vector<double> split_shares = {0.05, 0.2, 0.4};
  bool quick = false, keep_frames = false, no_plot = false;
  std::vector<std::string> only;  // --modes: the modes to render (empty: all)
  std::string reuse_reference;    // --reuse-reference: an earlier bench's folder
  std::string light_cache;        // --light-cache: every child's (empty: none)
  bool frames_given = false, size_given = false;
};

struct ModeSpec {
  std::string name;
  std::vector<std::string> options;  // what `render` gets beyond the common options
};

std::string share_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Every mode of the comparison, the reference first (its frames are what the others are
// measured against).
std::vector<ModeSpec> modes(const BenchSettings& s) {
  const std::string every = std::to_string(s.key_every);
  // The default antialiasing (coverage) is what `trace+filter`, `fixed` and `hybrid`
  // get; the paper's filter and none are rows of their own.
  std::vector<ModeSpec> m = {
      {"reference", {"--mode", "reference"}},
      {"trace", {"--mode", "trace", "--filter", "none"}},
      {"trace+filter", {"--mode", "trace"}},
      {"trace+paper", {"--mode", "trace", "--filter", "paper"}},
      {"fixed", {"--mode", "fixed", "--key-every", every}},
      {"hybrid", {"--mode", "hybrid", "--key-every", every}},
      // The method's frames before the antialiasing, and with the paper's filter.
      {"hybrid-nofilter", {"--mode", "hybrid", "--key-every", every, "--filter", "none"}},
      {"hybrid-paper", {"--mode", "hybrid", "--key-every", every, "--filter", "paper"}},
      // Every diffuse hit of the re-traced rays shaded, none taken from the keyframes.
      {"hybrid-shaded",
       {"--mode", "hybrid", "--key-every", every, "--secondary-shading", "trace"}},
      // ... taken only where the keyframes' pixels show the point, not from what their
      // own mirrors and glass showed.
      {"hybrid-pixels",
       {"--mode", "hybrid", "--key-every", every, "--secondary-shading", "pixels"}},
      // Every hole pixel shaded by the tracer, none from its segment's middle frame.
      {"hybrid-holes-traced",
       {"--mode", "hybrid", "--key-every", every, "--hole-shading", "trace"}},
      // The pixels where objects meet as the warps give them, not traced.
      {"hybrid-edges-warped",
       {"--mode", "hybrid", "--key-every", every, "--edge-pixels", "warp"}},
      // The traced diffuse pixels (edges, holes) shaded by the tracer (and the middle
      // frame's records), not taken from the keyframes' pixels.
      {"hybrid-traced-shaded",
       {"--mode", "hybrid", "--key-every", every, "--traced-shading", "trace"}},
      // The coverage filter's other detections: every pixel's rooks (as the reference),
      // and the silhouettes followed from the pixel centres without the probes.
      {"hybrid-rooks",
       {"--mode", "hybrid", "--key-every", every, "--coverage-detection", "rooks"}},
      {"hybrid-grow",
       {"--mode", "hybrid", "--key-every", every, "--coverage-detection", "grow"}}};
  for (double share : s.split_shares)
    m.push_back(
        {"hybrid-s" + share_text(share),
         {"--mode", "hybrid", "--key-every", every, "--split-share", share_text(share)}});
  if (!s.only.empty()) {
    std::vector<ModeSpec> kept;
    for (const ModeSpec& spec : m)
      if (spec.name == "reference" ||
          std::find(s.only.begin(), s.only.end(), spec.name) != s.only.end())
        kept.push_back(spec);
    for (const std::string& name : s.only)
      if (std::none_of(m.begin(), m.end(),
                       [&](const ModeSpec& x) { return x.name == name; }))
        throw UsageError("--modes: no mode '" + name + "'");
    m = kept;
  }
  return m;
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

double rss_mb_now() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kib = 0;
      status >> kib;
      return kib * 1024 / 1e6;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0;
}

int run_bench(BenchSettings s) {
  if (s.quick) {
    if (!s.size_given) s.size = "96x72";
    if (!s.frames_given) s.frames = "0-11";
  }
  const ImageSize size = parse_size(s.size);
  const FrameRange range = parse_frame_range(s.frames);
  const std::vector<ModeSpec> specs = modes(s);  // refuses an unknown --modes first
  const fs::path dir(s.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("--out '" + s.out + "': cannot create the folder: " + ec.message());
  check_writable_folder((dir / "bench.csv").string());
  const std::string self = self_executable();
  const std::string frames_text =
      std::to_string(range.first) + "-" + std::to_string(range.last);
  const int frames = range.last - range.first + 1;

  // The options every child gets: the same walkthrough, size and threads.
  auto common = [&](const fs::path& mode_dir, bool stats) {
    std::vector<std::string> a = {self,        "render",
                                  "--scene",   s.scene,
                                  "--scale",   share_text(s.scale),
                                  "--up",      s.up,
                                  "--frames",  frames_text,
                                  "--size",    s.size,
                                  "--fps",     share_text(s.fps),
                                  "--threads", std::to_string(s.threads),
                                  "--out",     (mode_dir / "%04d.exr").string(),
                                  "--quiet"};
    if (stats) a.insert(a.end(), {"--stats", (mode_dir / "stats.jsonl").string()});
    if (!s.light_cache.empty()) a.insert(a.end(), {"--light-cache", s.light_cache});
    return a;
  };
  auto run_render = [&](const std::string& name, std::vector<std::string> args) {
    const ChildRun r = run_child(self, args);
    if (r.exit_status != 0)
      throw Error("mode " + name + ": `render` exited with status " +
                  std::to_string(r.exit_status) + " (" + joined(args) + ")");
    return r;
  };

  BenchReport report;
  report.scene = s.scene;
  report.frames_text = frames_text;
  report.frames = frames;
  report.width = size.width;
  report.height = size.height;
  report.threads = s.threads;
  report.bench_rss_mb = rss_mb_now();

  // The scene setup alone (load, BVH, light), the part of every mode's time that does
  // not depend on the frames: one 8x8 frame of the cheapest mode.
  {
    const fs::path setup_dir = dir / "setup";
    std::vector<std::string> a = {self,
                                  "render",
                                  "--scene",
                                  s.scene,
                                  "--scale",
                                  share_text(s.scale),
                                  "--up",
                                  s.up,
                                  "--frames",
                                  std::to_string(range.first),
                                  "--size",
                                  "8x8",
                                  "--mode",
                                  "trace",
                                  "--no-filter",
                                  "--threads",
                                  std::to_string(s.threads),
                                  "--out",
                                  (setup_dir / "%04d.exr").string(),
                                  "--quiet"};
    if (!s.light_cache.empty()) {
      // Once to keep the light (if it is not kept yet), then the setup that loads it.
      a.insert(a.end(), {"--light-cache", s.light_cache});
      std::fprintf(stderr, "bench: scene setup, the light kept in %s ...",
                   s.light_cache.c_str());
      const ChildRun first = run_render("setup", a);
      std::fprintf(stderr, " %.2f s\n", first.wall_seconds);
      report.light_cache = s.light_cache;
      report.setup_computing_seconds = first.wall_seconds;
    }
    std::fprintf(stderr, "bench: scene setup (one 8x8 frame) ...");
    const ChildRun r = run_render("setup", a);
    std::fprintf(stderr, " %.2f s\n", r.wall_seconds);
    report.setup_seconds = r.wall_seconds;
    report.setup_peak_rss_mb = r.peak_rss_bytes / 1e6;
    fs::remove_all(setup_dir, ec);
  }

  // What makes two benches' frames comparable: everything every child gets but its
  // folder.
  const nlohmann::json walkthrough_key = {{"scene", s.scene},    {"scale", s.scale},
                                          {"up", s.up},          {"frames", frames_text},
                                          {"size", s.size},      {"fps", s.fps},
                                          {"threads", s.threads}};
  fs::path reference_dir = dir / "reference";
  for (std::size_t m = 0; m < specs.size(); ++m) {
    const ModeSpec& spec = specs[m];
    BenchRow row;
    row.mode = spec.name;
    row.options = joined(spec.options);
    if (spec.name == "reference" && !s.reuse_reference.empty()) {
      // An earlier bench's reference of the same walkthrough: its frames, stats and time.
      reference_dir = fs::path(s.reuse_reference) / "reference";
      row.run = read_run_record(reference_dir, walkthrough_key);
      std::fprintf(stderr, "bench: [%zu/%zu] reference: reused from %s (%.2f s)\n", m + 1,
                   specs.size(), reference_dir.string().c_str(), row.run.wall_seconds);
      row.stages = read_stage_figures((reference_dir / "stats.jsonl").string(), frames);
      report.rows.push_back(std::move(row));
      continue;
    }
    const fs::path mode_dir = dir / spec.name;
    fs::remove_all(mode_dir,
                   ec);  // no frame of an earlier run may stand in for a missing one
    std::vector<std::string> args = common(mode_dir, true);
    // The scoring reads only the colour (and the reference's flow): the other modes
    // write R G B alone, so that their times are the rendering's, not the writing of
    // nine more channels and the flow they would need (the same for every mode).
    if (spec.name != "reference") args.insert(args.end(), {"--exr-channels", "color"});
    args.insert(args.end(), spec.options.begin(), spec.options.end());
    std::fprintf(stderr, "bench: [%zu/%zu] %s: render %s ...", m + 1, specs.size(),
                 spec.name.c_str(), joined(spec.options).c_str());
    row.run = run_render(spec.name, args);
    std::fprintf(stderr, " %.2f s, peak RSS %.1f MB\n", row.run.wall_seconds,
                 row.run.peak_rss_bytes / 1e6);
    write_run_record(mode_dir, walkthrough_key, spec.options, row.run);
    row.stages = read_stage_figures((mode_dir / "stats.jsonl").string(), frames);
    report.rows.push_back(std::move(row));
  }

  // The error of every mode but the reference against the reference's frames.
  ViewingConditions viewing;
  viewing.fps = s.fps;
  viewing.tracking = Tracking::Pursuit;
  validate(viewing);
  report.viewing = describe(viewing);
  std::fprintf(
      stderr,
      "bench: comparing %d frames of %zu modes with the reference (AQM: %s) ...\n",
      frames, specs.size() - 1, report.viewing.c_str());
  std::vector<OutputPattern> tests;
  for (std::size_t m = 1; m < specs.size(); ++m)
    tests.emplace_back((dir / specs[m].name / "%04d.exr").string());
  const int metric_threads = s.threads == 0 ? 2 : std::clamp(s.threads, 1, 2);
  const std::vector<ModeError> errors =
      compare_to_reference(OutputPattern((reference_dir / "%04d.exr").string()), tests,
                           range.first, range.last, viewing, metric_threads);
  report.rows[0].error.psnr_db = report.rows[0].error.min_psnr_db =
      99;  // identical by definition
  for (std::size_t m = 1; m < specs.size(); ++m) report.rows[m].error = errors[m - 1];
  // What the hybrid's derived frames add to the one-sample trace's error is what its
  // planner estimates: the trace with the same antialiasing where the bench has it.
  const std::vector<double>* trace_shares = nullptr;
  for (const char* baseline : {"trace+filter", "trace"})
    for (std::size_t m = 1; m < specs.size() && !trace_shares; ++m)
      if (report.rows[m].mode == baseline) {
        trace_shares = &report.rows[m].error.frame_shares;
        report.planner_baseline = baseline;
      }
  for (std::size_t m = 1; m < specs.size(); ++m) {
    BenchRow& row = report.rows[m];
    if (row.stages.frames > row.stages.keyframes &&
        row.options.find("hybrid") != std::string::npos) {
      row.planner = planner_agreement((dir / row.mode / "stats.jsonl").string(),
                                      range.first, row.error.frame_shares, trace_shares);
      write_segments_csv((dir / row.mode / "segments.csv").string(), row.planner);
    }
  }
  finish_rows(report);

  if (!s.keep_frames)
    for (const ModeSpec& spec : specs)
      for (int i = range.first; i <= range.last; ++i)
        fs::remove(OutputPattern((dir / spec.name / "%04d.exr").string()).path(i), ec);

  write_bench_csv((dir / "bench.csv").string(), report);
  std::string plot_problem;
  std::string plot_note =
      "Plot: `bench.png` (time against error), drawn by gnuplot from `bench.gp`.";
  if (s.no_plot) {
    plot_note = "Plot: not drawn (`--no-plot`).";
  } else {
    plot_problem = draw_bench_plot((dir / "bench.gp").string(),
                                   (dir / "bench.png").string(), report);
    if (!plot_problem.empty()) plot_note = "Plot: not drawn: " + plot_problem + ".";
  }
  write_bench_markdown((dir / "bench.md").string(), report, plot_note);
  std::ifstream md(dir / "bench.md");
  std::cout << md.rdbuf() << std::flush;
  if (!plot_problem.empty()) {
    std::fprintf(stderr,
                 "walkthrough: error: bench.png: %s; bench.csv and bench.md are written "
                 "(use --no-plot to skip the plot)\n",
                 plot_problem.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, int* status) {
  auto settings = std::make_shared<BenchSettings>();
  BenchSettings& s = *settings;
  CLI::App* cmd =
      app.add_subcommand("bench",
                         "Render one walkthrough in every mode (each a child `render`) "
                         "and tabulate run time against error vs the reference");
  cmd->add_option("--scene", s.scene, "atrium, cornell, or an OBJ file")
      ->capture_default_str();
  cmd->add_option("--scale", s.scale,
                  "OBJ: scale to metres (the conference room needs 0.003)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--up", s.up, "OBJ: up axis")
      ->capture_default_str()
      ->check(CLI::IsMember({"y", "z"}));
  cmd->add_option("--frames", s.frames,
                  "frames A-B, 0-based and inclusive (--quick: 0-11)")
      ->capture_default_str()
      ->each([&s](const std::string&) { s.frames_given = true; });
  cmd->add_option("--size", s.size, "image size WxH (--quick: 96x72)")
      ->capture_default_str()
      ->each([&s](const std::string&) { s.size_given = true; });
  cmd->add_flag(
      "--quick", s.quick,
      "a tiny run (96x72, 12 frames) that checks the pipeline, not the figures");
  cmd->add_option("--threads", s.threads, "threads of every child (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--key-every", s.key_every,
                  "keyframe spacing of fixed and the hybrid's initial segments")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--split-shares", s.split_shares,
                  "extra hybrid runs at these --split-share values (besides the default)")
      ->capture_default_str()
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--fps", s.fps,
                  "playback rate: for the hybrid's metric and the evaluation's")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", s.out,
                  "folder for bench.csv, bench.md, bench.png and each mode's stats")
      ->required();
  cmd->add_flag("--keep-frames", s.keep_frames,
                "keep every mode's EXR frames (by default only the stats are kept)");
  cmd->add_flag("--no-plot", s.no_plot, "do not draw bench.png (no gnuplot needed)");
  cmd->add_option("--modes", s.only,
                  "render only these modes (the reference is always measured), e.g. "
                  "--modes trace,hybrid")
      ->delimiter(',');
  cmd->add_option("--reuse-reference", s.reuse_reference,
                  "take the reference from an earlier bench's folder (run with "
                  "--keep-frames, same walkthrough, size, frames, fps and threads)");
  cmd->add_option("--light-cache", s.light_cache,
                  "every child keeps and loads the scene's indirect light in this folder "
                  "(render --light-cache): the modes' times then leave out its gather, "
                  "as a render farm's or a repeated render's do");
  cmd->callback([settings, status] { *status = run_bench(*settings); });
}

}  // namespace wt
