#include "tools/walkthrough/render_command.hpp"

#include "budgets/byte_size.hpp"
#include "budgets/memory_account.hpp"
#include "budgets/memory_plan.hpp"
#include "engine/plan/chunk_range.hpp"
#include "engine/run/render_run.hpp"
#include "engine/util/error.hpp"
#include "io/output_pattern.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/walkthrough/progress.hpp"
#include "tools/walkthrough/signals.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <memory>

namespace wt {

namespace {

// The command line as the run's options: values parsed and checked here (usage errors,
// status 2), everything else by the run.
RunOptions run_options(const RenderSettings& s) {
  RunOptions o;
  const ImageSize size = parse_size(s.size);
  const OutputPattern pattern(s.out);  // checked even when no image is written
  o.width = size.width;
  o.height = size.height;
  o.mode = parse_mode(s.mode);
  o.memory_budget = parse_byte_size(s.memory, "--memory");
  if (!s.pipe.empty() && !s.encode.empty())
    throw Error("give --pipe or --encode, not both");
  // With --pipe or --encode, image files are written only when --out is given too.
  if (s.out_given || (s.pipe.empty() && s.encode.empty())) o.out_pattern = s.out;
  if (s.pipe == "y4m") o.video = VideoKind::Y4m;
  if (s.pipe == "rgb24") o.video = VideoKind::Rgb24;
  if (s.pipe == "rgb48le") o.video = VideoKind::Rgb48le;
  if (!s.pipe.empty() && ::isatty(STDOUT_FILENO))
    throw UsageError("--pipe " + s.pipe +
                     ": stdout is a terminal; pipe the video into a program "
                     "(... | ffmpeg -i - out.mp4) or redirect it to a file");
  if (!s.encode.empty()) {
    // The encoder writes H.264: refuse a container that cannot hold it before any work
    // (ffmpeg would fail only at its first frame, after the BVH).
    std::string ext = std::filesystem::path(s.encode).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    static const char* const kContainers[] = {".mp4", ".m4v", ".mov",
                                              ".mkv", ".avi", ".ts"};
    if (std::find(std::begin(kContainers), std::end(kContainers), ext) ==
        std::end(kContainers))
      throw UsageError("--encode '" + s.encode +
                       "': H.264 is written into .mp4, .m4v, .mov, .mkv, .avi or .ts" +
                       (ext.empty() ? std::string(" (the name has no extension)")
                                    : " (not " + ext + ")"));
    o.video = VideoKind::Encode;
    o.video_file = s.encode;
  }
  o.y4m_420 = s.y4m420;
  o.scene = s.scene;
  o.obj = obj_options(s.file);
  o.path_file = s.path_file;
  o.length = s.length;
  o.repeat = s.repeat;
  if (!s.frames.empty()) o.frames = FrameSelection::parse(s.frames);
  if (!s.chunk.empty()) {
    const ChunkIndex c = parse_chunk(s.chunk);
    o.chunk_index = c.index;
    o.chunk_count = c.count;
  }
  o.key_every = s.key_every;
  o.placement.key_every = s.key_every;
  o.placement.split_share = s.split_share;
  o.placement.object_share = s.object_share;
  o.placement.min_group = s.min_group;
  o.viewing.ppd = s.ppd;
  o.viewing.fps = s.fps;  // 0: the path's rate
  o.viewing.peak_luminance = s.peak;
  o.viewing.black_level = s.black_level;
  o.viewing.ambient_lux = s.ambient;
  o.viewing.exposure = s.exposure;
  o.viewing.tracking = parse_tracking(s.tracking);
  o.threads = s.threads;
  o.antialiasing = s.no_filter ? Antialiasing::None : parse_antialiasing(s.filter);
  o.coverage_detection = parse_coverage_detection(s.coverage_detection);
  o.sigma_space = s.sigma_space;
  o.sigma_time = s.sigma_time;
  o.keyframe_shading = s.secondary_shading != "trace";
  o.keyframe_reflections = s.secondary_shading == "keyframes";
  o.middle_shading = s.hole_shading == "middle";
  o.trace_edges = s.edge_pixels == "trace";
  o.traced_from_keyframes = s.traced_shading == "keyframes";
  o.float_color = s.float_color;
  o.exr_channels = s.exr_channels == "color" ? ExrChannels::Color : ExrChannels::All;
  o.png16 = s.png16;
  o.stats_file = s.stats_file;
  o.light_cache = s.light_cache;
  if (o.light_cache.empty())
    if (const char* e = std::getenv("WALKTHROUGH_LIGHT_CACHE"); e && *e)
      o.light_cache = e;
  o.resume = s.resume;
  o.overwrite = s.overwrite;
  return o;
}

void print_setup(const RunSetup& u, const RenderSettings& s, const RunOptions& o) {
  std::fprintf(
      stderr,
      "walkthrough: scene '%s', %zu triangles, %zu objects; frames %s of %d "
      "at %dx%d, mode %s\n"
      "  scene %.2f s, BVH + light setup %.2f s (BVH %.1f MiB, build peak %.1f "
      "MiB), %d light samples\n"
      "  memory: budget %s, plan %s (frame pool %d, window %d, keyframes %d%s)\n",
      u.scene_name.c_str(), u.triangles, u.objects, u.selection.c_str(), u.frame_count,
      o.width, o.height, s.mode.c_str(), u.load_seconds, u.tracer_seconds,
      static_cast<double>(u.bvh_bytes) / (1 << 20),
      static_cast<double>(u.bvh_build_peak_bytes) / (1 << 20), u.light_samples,
      format_bytes(o.memory_budget).c_str(), format_bytes(u.plan_bytes).c_str(),
      u.pool_frames, u.window_frames, u.keyframes_held,
      u.keyframes_held < u.keyframes_wanted
          ? (" of the " + std::to_string(u.keyframes_wanted) + " the recursion may need")
                .c_str()
          : "");
  if (!u.viewing.empty()) std::fprintf(stderr, "  metric: %s\n", u.viewing.c_str());
  if (!u.light.empty()) std::fprintf(stderr, "  light: %s\n", u.light.c_str());
  if (!u.textures.empty()) std::fprintf(stderr, "  textures: %s\n", u.textures.c_str());
  if (!u.light_cache.empty())
    std::fprintf(stderr, "  light cache: %s\n", u.light_cache.c_str());
}

std::string plural(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// What --resume keeps and renders again, and why; or which frames a run overwrites.
void print_existing(const RunSetup& u, const RenderSettings& s) {
  const int total = u.selected;
  if (!s.resume) {
    if (u.existing > 0)
      std::fprintf(stderr,
                   "walkthrough: overwriting %s of %s that exist already "
                   "(--resume keeps them, --no-overwrite refuses)\n",
                   plural(u.existing, "frame", "frames").c_str(), u.selection.c_str());
    return;
  }
  if (u.nothing_to_do) {
    std::fprintf(stderr,
                 "walkthrough: --resume: all %s of %s are complete (fingerprint %s); "
                 "nothing to render\n",
                 plural(total, "frame", "frames").c_str(), u.selection.c_str(),
                 u.fingerprint.c_str());
    return;
  }
  const int missing = total - u.existing;
  std::fprintf(stderr, "walkthrough: --resume: %s kept, %s missing",
               plural(u.kept, "frame", "frames").c_str(),
               plural(missing, "frame", "frames").c_str());
  if (u.other_run > 0) std::fprintf(stderr, ", %d made by another run", u.other_run);
  if (u.unmarked > 0)
    std::fprintf(stderr,
                 ", %d without a fingerprint (another program's or an older one's)",
                 u.unmarked);
  std::fprintf(stderr, "; rendering %d, from frame %d\n", total - u.kept,
               u.first_missing);
  if (u.other_run > 0) {
    std::fprintf(stderr, "  frame %d was made with other options:", u.first_other_run);
    for (const std::string& d : u.differences)
      std::fprintf(stderr, "\n    %s", d.c_str());
    std::fprintf(stderr, "\n");
  }
}

void print_summary(const RunSummary& r, const RunSetup& u, RenderMode mode, int pixels) {
  const int written = r.written;
  if (mode == RenderMode::Hybrid)
    std::fprintf(stderr,
                 "walkthrough: hybrid: %s and %s written; %s, %d split; "
                 "specular analysis skipped in %d (no view-dependent pixel in view); "
                 "camera at rest in %d (%s reused)\n",
                 plural(r.keyframes, "keyframe", "keyframes").c_str(),
                 plural(written - r.keyframes, "derived frame", "derived frames").c_str(),
                 plural(r.analyses, "segment analysis", "segment analyses").c_str(),
                 r.splits, r.specular_skipped, r.at_rest,
                 plural(r.reused, "frame", "frames").c_str());
  if (r.keyframes_traced_again > 0)
    std::fprintf(stderr,
                 "walkthrough: %s traced again: --memory holds %d keyframes, deeper "
                 "splits needed more (the frames are the same)\n",
                 plural(r.keyframes_traced_again, "keyframe", "keyframes").c_str(),
                 u.keyframes_held);
  if (r.secondary_hits > 0)
    std::fprintf(stderr,
                 "walkthrough: re-traced mirror and glass rays: %.1f %% of their %.2f M "
                 "diffuse hits shaded from the keyframes (%.1f %% from their "
                 "reflections, %.1f %% from the segments' middle frames)\n",
                 100.0 * static_cast<double>(r.secondary_hits_from_keyframes) /
                     static_cast<double>(r.secondary_hits),
                 static_cast<double>(r.secondary_hits) * 1e-6,
                 100.0 * static_cast<double>(r.secondary_hits_from_reflections) /
                     static_cast<double>(r.secondary_hits),
                 100.0 * static_cast<double>(r.secondary_hits_from_middle) /
                     static_cast<double>(r.secondary_hits));
  if (r.from_keyframes > 0)
    std::fprintf(stderr,
                 "walkthrough: traced pixels: %.2f M diffuse ones shaded from the "
                 "keyframes' pixels that show them\n",
                 static_cast<double>(r.from_keyframes) * 1e-6);
  if (r.middle_traced > 0)
    std::fprintf(stderr,
                 "walkthrough: holes: %.2f M pixels shaded from their segments' middle "
                 "frames, which traced %.2f M pixels ahead for them\n",
                 static_cast<double>(r.from_middle) * 1e-6,
                 static_cast<double>(r.middle_traced) * 1e-6);
  std::fprintf(
      stderr,
      "walkthrough: %d frames, trace %.3f s/frame, warp+blend %.3f s/frame, "
      "AQM %.3f s/frame, filter %.3f s/frame, output %.3f s/frame, %.1f %% of "
      "pixels traced, %.2f M primary rays/s\n"
      "  stages busy (s): source %.2f (keyframe trace %.2f on its own thread), "
      "filter+flow %.2f, output %.2f; "
      "source waited %.2f for a free frame; wall %.2f\n"
      "  memory: peak accounted %s + program %s of the budget %s; peak RSS %s\n",
      written, written ? r.trace_seconds / written : 0.0,
      written ? r.warp_seconds / written : 0.0, written ? r.aqm_seconds / written : 0.0,
      written ? r.filter_seconds / written : 0.0,
      written ? r.output_seconds / written : 0.0,
      written ? 100.0 * static_cast<double>(r.traced_pixels) /
                    (static_cast<double>(written) * pixels)
              : 0.0,
      r.trace_seconds > 0 ? static_cast<double>(r.primary_rays) / r.trace_seconds * 1e-6
                          : 0.0,
      r.source_busy, r.keyframe_busy, r.filter_busy, r.output_busy, r.source_waited,
      r.wall, format_bytes(r.peak_accounted).c_str(),
      format_bytes(kProgramBaselineBytes).c_str(), format_bytes(r.budget).c_str(),
      format_bytes(peak_rss_bytes()).c_str());
  std::fprintf(stderr,
               "walkthrough: range %d-%d: %d frames rendered for %d of the range, %llu "
               "primary rays in whole-frame traces "
               "(keyframes, trace and reference frames)\n",
               u.first, u.last, r.rendered, written,
               static_cast<unsigned long long>(r.all_primary_rays));
}

int run_render(const RenderSettings& s) {
  const RunOptions options = run_options(s);
  const ProgressStyle style =
      s.quiet ? ProgressStyle::None : parse_progress_style(s.progress);
  // Before the set-up: a first Ctrl-C there stops before the first frame, a second one
  // aborts the set-up at once.
  install_stop_signals();
  Progress setup_progress(style, 0, 0, s.progress_every, options.memory_budget);
  SetupHooks stages;
  stages.begins = [&](const std::string& what) { setup_progress.stage_begins(what); };
  stages.ends = [&](const std::string& what, double seconds) {
    setup_progress.stage_ends(what, seconds);
  };
  RenderRun run(options, stages);
  const RunSetup& u = run.setup();
  if (u.nothing_to_do) {
    if (!s.quiet) print_existing(u, s);
    return 0;
  }
  if (!s.quiet) {
    print_setup(u, s, options);
    print_existing(u, s);
    if (options.video == VideoKind::Encode && (options.width % 2 || options.height % 2))
      std::fprintf(stderr,
                   "walkthrough: --encode: %dx%d is padded with black to %dx%d (4:2:0 "
                   "video needs even sizes)\n",
                   options.width, options.height, options.width + options.width % 2,
                   options.height + options.height % 2);
  }
  Progress progress(style, u.selected, u.kept, s.progress_every, options.memory_budget);
  RunHooks hooks;
  hooks.progress = [&](int done, int, std::int64_t memory) {
    progress.update(done, memory + kProgramBaselineBytes);
  };
  hooks.stop = [] { return stop_requested(); };
  progress.start();
  const RunSummary r = run.run(hooks);
  progress.finish(u.kept + r.written, r.stopped);
  if (!s.quiet) print_summary(r, u, options.mode, options.width * options.height);
  if (r.stopped) {
    std::fprintf(stderr,
                 "walkthrough: stopped by signal %d after %s written by this run (%d of "
                 "the selection's %d on disk); --resume renders the rest\n",
                 stop_signal(), plural(r.written, "whole frame", "whole frames").c_str(),
                 u.kept + r.written, u.selected);
    return 128 + stop_signal();
  }
  return 0;
}
}  // namespace

void add_render_command(CLI::App& app, int* status) {
  auto settings = std::make_shared<RenderSettings>();
  CLI::App* cmd =
      app.add_subcommand("render", "Render a walkthrough to an image sequence");
  RenderSettings& s = *settings;
  cmd->add_option("--scene", s.scene, "atrium, cornell, or an OBJ file")
      ->capture_default_str();
  add_scene_file_options(cmd, s.file);
  cmd->add_option(
      "--path", s.path_file,
      "camera path (JSON); default: the scene's own, or a walk inside its bounds");
  cmd->add_option("--length", s.length, "resample the path to N frames")
      ->check(CLI::Range(2, 100000000));
  cmd->add_option("--repeat", s.repeat, "play the path K times, forth and back")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  CLI::Option* frames_option = cmd->add_option(
      "-f,--frames", s.frames,
      "frames, 0-based and inclusive: A-B, A-BxSTEP (every STEP-th), lists A,B,C-D "
      "(default: all)");
  cmd->add_option("--chunk", s.chunk,
                  "render farms: the i-th of N ranges of whole keyframe segments, "
                  "1-based, e.g. 2/3")
      ->excludes(frames_option);
  cmd->add_option("--size", s.size, "image size WxH")->capture_default_str();
  cmd->add_option(
         "--mode", s.mode,
         "hybrid (AQM-guided keyframes and re-tracing), fixed (keyframes every N, warped "
         "in-betweens), trace (1 sample per pixel), reference (adaptive supersampling)")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "reference", "fixed", "hybrid"}));
  cmd->add_option("--key-every", s.key_every,
                  "initial keyframe spacing N (fixed and hybrid): keyframes at 0, N, 2N, "
                  "... and the last frame")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option(
         "--split-share", s.split_share,
         "hybrid: split a segment when more of its unmasked pixels are above 1 JND")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0))
      ->check(finite_number());
  cmd->add_option(
         "--object-share", s.object_share,
         "hybrid: re-trace a view-dependent object with more of its pixels above 1 JND")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0))
      ->check(finite_number());
  cmd->add_option("--min-group", s.min_group,
                  "hybrid: ... or an 8-connected group of this many pixels above 2 JND")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--ppd", s.ppd, "metric: pixels per degree")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  cmd->add_option("--fps", s.fps,
                  "metric and playback: frames per second (default: the path's, 30 for "
                  "the built-in paths)")
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  cmd->add_option("--peak", s.peak, "metric: display peak luminance in cd/m^2")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  cmd->add_option("--black-level", s.black_level,
                  "metric: display luminance at value 0, cd/m^2")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->check(finite_number());
  cmd->add_option("--ambient", s.ambient,
                  "metric: room light on the screen, lux (1 % is reflected)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->check(finite_number());
  cmd->add_option("--tracking", s.tracking,
                  "metric: eye tracking, pursuit, none or conservative")
      ->capture_default_str()
      ->check(CLI::IsMember({"pursuit", "none", "conservative"}));
  cmd->add_option("--memory", s.memory,
                  "memory budget (e.g. 256M, 2G): the run is planned to fit, and refused "
                  "before any work when it cannot")
      ->capture_default_str();
  cmd->add_option("-j,--threads", s.threads, "threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  cmd->add_option("-o,--out", s.out,
                  "output PATTERN with %04d or #### in the file name; .exr or .png")
      ->capture_default_str()
      ->each([&s](const std::string&) { s.out_given = true; });
  cmd->add_option(
         "--pipe", s.pipe,
         "stream the frames to stdout: y4m (4:4:4 8-bit full range), rgb24 or rgb48le")
      ->check(CLI::IsMember({"y4m", "rgb24", "rgb48le"}));
  cmd->add_flag("--y4m-420", s.y4m420, "y4m as 4:2:0 (even sizes only)");
  cmd->add_option("--encode", s.encode,
                  "encode with ffmpeg into FILE (e.g. out.mp4; H.264)");
  cmd->add_option("--filter", s.filter,
                  "antialiasing: coverage (silhouettes from sub-pixel visibility), paper "
                  "(the motion-compensated Gaussian) or none; never in reference mode")
      ->capture_default_str()
      ->check(CLI::IsMember({"coverage", "paper", "none"}));
  cmd->add_flag("--no-filter", s.no_filter, "the same as --filter none");
  cmd->add_option("--coverage-detection", s.coverage_detection,
                  "coverage filter: which pixels' four rooks are traced to find the "
                  "silhouettes: probes (next to another surface's pixel centre, where "
                  "one probing rook finds one, and around each silhouette found), grow "
                  "(the same without the probes) or rooks (every pixel's)")
      ->capture_default_str()
      ->check(CLI::IsMember({"probes", "grow", "rooks"}));
  cmd->add_option(
         "--secondary-shading", s.secondary_shading,
         "derived frames (fixed, hybrid): diffuse surfaces that re-traced mirror "
         "and glass rays hit take their shading from the keyframes that saw "
         "them, in their pixels or through their own mirrors and glass "
         "(keyframes), in their pixels only (pixels), or are shaded by the "
         "tracer (trace)")
      ->capture_default_str()
      ->check(CLI::IsMember({"keyframes", "pixels", "trace"}));
  cmd->add_option("--hole-shading", s.hole_shading,
                  "hybrid: each segment's middle frame is derived first and the points "
                  "of the other frames' holes that its traced pixels hold are shaded "
                  "from them (middle), or every hole pixel is shaded by the tracer "
                  "(trace); with --secondary-shading keyframes or pixels")
      ->capture_default_str()
      ->check(CLI::IsMember({"middle", "trace"}));
  cmd->add_option("--edge-pixels", s.edge_pixels,
                  "hybrid and fixed: derived frames trace the pixels where two objects "
                  "meet (trace), or keep what the warps give there (warp)")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "warp"}));
  cmd->add_option("--traced-shading", s.traced_shading,
                  "hybrid and fixed: a derived frame's traced diffuse pixels (edges, "
                  "holes) take their shading from the keyframes' pixels that show their "
                  "point, as the warp's pixels do (keyframes), or from the middle "
                  "frame's records and the tracer (trace); with --secondary-shading "
                  "keyframes or pixels")
      ->capture_default_str()
      ->check(CLI::IsMember({"keyframes", "trace"}));
  cmd->add_option("--filter-sigma-space", s.sigma_space,
                  "paper filter: Gaussian width in pixels (5 taps)")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 10.0))
      ->check(finite_number());
  cmd->add_option("--filter-sigma-time", s.sigma_time,
                  "paper filter: Gaussian width in frames (9 taps along the flow)")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 100.0))
      ->check(finite_number());
  cmd->add_flag("--float", s.float_color, "EXR colour as float instead of half");
  cmd->add_option("--exr-channels", s.exr_channels,
                  "EXR channels: all (R G B, Z, id and the pixel flow) or color (R G B "
                  "only: no flow to compute, an eighth of the bytes)")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "color"}));
  cmd->add_flag("--png16", s.png16, "16-bit PNG instead of 8-bit");
  cmd->add_option("--exposure", s.exposure,
                  "display exposure (PNG output and the metric)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  cmd->add_option("--stats", s.stats_file, "per-frame statistics as JSON lines");
  cmd->add_option("--light-cache", s.light_cache,
                  "keep the scene's indirect light in this folder between runs (render "
                  "farm chunks, --resume, the next render of the scene load it instead "
                  "of computing it; default $WALKTHROUGH_LIGHT_CACHE, else none)");
  cmd->add_flag("--resume", s.resume,
                "keep the frames on disk that this run's options made (their "
                "fingerprint matches); render the rest (and the neighbours they need); "
                "--stats is appended to");
  cmd->add_flag("--overwrite,!--no-overwrite", s.overwrite,
                "without --resume: replace frame files that exist (the default, said "
                "on stderr), or refuse the run before any work (--no-overwrite)");
  cmd->add_flag("-q,--quiet", s.quiet, "no progress, set-up report or summary");
  cmd->add_option(
         "--progress", s.progress,
         "progress on stderr: bar (rewritten in place), lines (plain, for logs), "
         "json (one object per line), none; auto: bar on a terminal, lines "
         "otherwise")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "bar", "lines", "json", "none"}));
  cmd->add_option("--progress-every", s.progress_every,
                  "lines: seconds between two progress lines")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0))
      ->check(finite_number());
  cmd->callback([settings, status] { *status = run_render(*settings); });
}

}  // namespace wt
