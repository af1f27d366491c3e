#include "tools/walkthrough/render_command.hpp"

#include "budgets/memory_account.hpp"
#include "engine/plan/chunk_range.hpp"
#include "engine/scene/error.hpp"
#include "engine/trace/embree_scene.hpp"
#include "engine/trace/tracer.hpp"
#include "io/atomic_file.hpp"
#include "io/exr_io.hpp"
#include "io/output_pattern.hpp"
#include "io/png_io.hpp"
#include "io/video_stream.hpp"
#include "io/scene_source.hpp"
#include "engine/aqm/viewing_conditions.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/warp/pixel_flow.hpp"
#include "tools/walkthrough/flow_planes.hpp"
#include "engine/stream/frame_stream.hpp"
#include "tools/walkthrough/run_memory.hpp"
#include "budgets/byte_size.hpp"
#include "budgets/frame_pool.hpp"
#include "budgets/memory_plan.hpp"
#include "tools/walkthrough/options.hpp"
#include "tools/walkthrough/progress.hpp"
#include "tools/walkthrough/signals.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <unistd.h>
#include <memory>

namespace wt {

namespace {
using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t) { return std::chrono::duration<double>(clock_type::now() - t).count(); }

// The per-frame statistics line of --stats (INTERFACE.md).
nlohmann::json stats_json(const Frame& frame, const FrameStats& st, const OutputJob& job, double output_seconds) {
  const double px = static_cast<double>(st.pixels);
  auto analysis_json = [](const SegmentAnalysis& a) {
    return nlohmann::json{{"a", a.segment.a},
                          {"b", a.segment.b},
                          {"middle", a.segment.middle()},
                          {"split", a.split},
                          {"camera_at_rest", a.camera_at_rest},
                          {"specular_analysis", a.specular_analysis},
                          {"share_above_1jnd", a.share_above_1jnd},
                          {"share_above_1jnd_unmasked", a.share_above_1jnd_all},
                          {"max_probability", a.max_probability},
                          {"hole_share", a.hole_share},
                          {"retrace_objects", a.retrace_objects}};
  };
  nlohmann::json j = {{"frame", frame.index},
                      {"kind", st.key ? "key" : "derived"},
                      {"traced_share", static_cast<double>(st.traced) / px},
                      {"traced_share_holes", static_cast<double>(st.holes) / px},
                      {"traced_share_objects", static_cast<double>(st.objects) / px},
                      {"reused_keyframe", st.reused},
                      {"primary_rays", st.primary_rays},
                      {"seconds",
                       {{"trace", st.trace_seconds},
                        {"warp", st.warp_seconds},
                        {"blend", st.blend_seconds},
                        {"flow", job.flow_seconds},
                        {"filter", job.filter_seconds},
                        {"aqm", st.aqm_seconds},
                        {"output", output_seconds}}}};
  if (st.segment) j["segment"] = analysis_json(*st.segment);
  if (!st.decisions.empty()) {
    j["decisions"] = nlohmann::json::array();
    for (const SegmentAnalysis& a : st.decisions) j["decisions"].push_back(analysis_json(a));
  }
  return j;
}

int run_render(const RenderSettings& s) {
  const ImageSize size = parse_size(s.size);
  const OutputPattern pattern(s.out);
  const RenderMode mode = parse_mode(s.mode);
  const std::int64_t budget = parse_byte_size(s.memory, "--memory");
  // With --pipe or --encode, image files are written only when --out is given too.
  const bool write_images = s.out_given || (s.pipe.empty() && s.encode.empty());
  if (!s.pipe.empty() && !s.encode.empty()) throw Error("give --pipe or --encode, not both");
  if (!s.encode.empty()) check_writable_folder(s.encode);
  // Report an unwritable output before any work; create the folder when it is missing.
  if (write_images) {
    const auto folder = std::filesystem::path(pattern.path(0)).parent_path();
    std::error_code ec;
    if (!folder.empty() && !std::filesystem::exists(folder)) std::filesystem::create_directories(folder, ec);
    check_writable_folder(pattern.path(0));
  }
  std::unique_ptr<std::ofstream> stats;
  if (!s.stats_file.empty()) {
    stats = std::make_unique<std::ofstream>(s.stats_file);
    if (!*stats) throw Error("--stats '" + s.stats_file + "': cannot open for writing");
  }

  ObjOptions obj;
  obj.scale = s.scale;
  obj.up = s.up == "z" ? UpAxis::Z : UpAxis::Y;
  const auto load_start = clock_type::now();
  SceneSource source = load_scene(s.scene, obj, s.path_file);
  const Walkthrough walk(source.path, s.length, s.repeat);
  FrameRange range = s.frames.empty() ? FrameRange{0, walk.frame_count() - 1} : parse_frames(s.frames);
  if (!s.chunk.empty()) {
    const ChunkRange c = chunk_range(KeySpacing(walk.frame_count(), s.key_every), parse_chunk(s.chunk));
    range = {c.first, c.last};
  }
  if (range.last >= walk.frame_count())
    throw Error("--frames '" + s.frames + "': the walkthrough has frames 0-" + std::to_string(walk.frame_count() - 1));
  const double load_seconds = seconds_since(load_start);

  // The filter needs 4 frames on each side (its 9 temporal taps); the flow alone needs 1.
  const bool filtering = !s.no_filter && mode != RenderMode::Reference;
  FilterOptions filter_options;
  filter_options.sigma_space = s.sigma_space;
  filter_options.sigma_time = s.sigma_time;
  filter_options.threads = s.threads > 0 ? s.threads : 2;
  // render's tracer prefilters patterns (TraceOptions' default): the filter passes them through.
  filter_options.antialiased_objects = antialiased_pattern_objects(source.scene, TraceOptions{}.prefilter_textures);
  validate(filter_options);
  const int halo = filtering ? filter_options.temporal_taps / 2 : 1;
  const bool exr = pattern.format() == ImageFormat::Exr;

  // The memory plan, first without the tracer's lighting (refused before the BVH is
  // built), then with it (refused before the first frame).
  RenderShapeInputs shape;
  shape.mode = mode;
  shape.width = size.width;
  shape.height = size.height;
  shape.filtering = filtering;
  shape.halo = halo;
  shape.key_every = s.key_every;
  shape.exr = write_images && exr;
  shape.png = write_images && !exr;
  shape.video = !s.pipe.empty() || !s.encode.empty();
  shape.scene = &source.scene;
  TraceOptions topt;
  topt.threads = s.threads;
  shape.lighting_bytes = static_cast<std::int64_t>(Tracer::lighting_bytes_upper_bound(source.scene, topt));
  const MemoryPlan plan = plan_memory(render_shape(shape));
  require_budget(plan, budget);  // before any work: nothing is built or traced yet
  MemoryAccount account(budget - kProgramBaselineBytes);
  const AccountedBytes scene_bytes(&account, static_cast<std::int64_t>(source.scene.bytes()), "the scene");
  const AccountedBytes lighting_bytes(&account, shape.lighting_bytes, "the light samples and indirect light");
  const Tracer tracer(source.scene, topt, &account);  // the BVH is counted by Embree's memory monitor
  if (!s.quiet)
    std::fprintf(stderr, "walkthrough: scene '%s', %zu triangles, %zu objects; frames %d-%d of %d at %dx%d, mode %s\n"
                         "  scene %.2f s, BVH + light setup %.2f s (BVH %.1f MiB, build peak %.1f MiB), %d light samples\n"
                         "  memory: budget %s, plan %s (frame pool %d, window %d, keyframes %d)\n",
                 source.scene.name.c_str(), source.scene.triangle_count(), source.scene.objects.size(), range.first,
                 range.last, walk.frame_count(), size.width, size.height, s.mode.c_str(), load_seconds,
                 tracer.setup_seconds(), static_cast<double>(tracer.embree().bytes()) / (1 << 20),
                 static_cast<double>(tracer.embree().build_peak_bytes()) / (1 << 20), tracer.light_sample_count(),
                 format_bytes(budget).c_str(), format_bytes(plan.total()).c_str(), plan.pool_frames, plan.window_frames,
                 plan.keyframes_held);

  // The video stream, a stage after the filter like the image files.
  std::unique_ptr<VideoSink> video;
  const double playback_fps = s.fps > 0 ? s.fps : walk.path().fps();
  if (s.pipe == "y4m") {
    std::fflush(stdout);
    video = std::make_unique<Y4mWriter>(STDOUT_FILENO, size.width, size.height, playback_fps, s.exposure,
                                        s.y4m420 ? Chroma::C420 : Chroma::C444);
  } else if (s.pipe == "rgb24" || s.pipe == "rgb48le") {
    std::fflush(stdout);
    video = std::make_unique<RawVideoWriter>(STDOUT_FILENO, size.width, size.height, s.exposure,
                                             s.pipe == "rgb24" ? RawVideoWriter::Format::Rgb24 : RawVideoWriter::Format::Rgb48le);
  } else if (!s.encode.empty()) {
    video = std::make_unique<EncoderProcess>(s.encode, size.width, size.height, playback_fps, s.exposure);
  }

  install_stop_signals();
  PlanOptions plan_options;
  plan_options.key_every = s.key_every;
  plan_options.split_share = s.split_share;
  plan_options.object_share = s.object_share;
  plan_options.min_group = s.min_group;
  ViewingConditions viewing;
  viewing.ppd = s.ppd;
  viewing.fps = s.fps > 0 ? s.fps : walk.path().fps();  // the path's rate unless --fps says otherwise
  viewing.peak_luminance = s.peak;
  viewing.exposure = s.exposure;
  viewing.tracking = parse_tracking(s.tracking);
  validate(viewing);
  if (mode == RenderMode::Hybrid && !s.quiet) std::fprintf(stderr, "  metric: %s\n", describe(viewing).c_str());
  FrameSource frames(mode, walk, tracer, size.width, size.height, s.key_every, plan_options, viewing, &account);
  const int total = range.last - range.first + 1;

  // --resume: frames whose files exist are complete (files appear only by rename). Work
  // restarts at the first missing one, with the halo of neighbours it needs; complete
  // files after it are left as they are.
  std::vector<bool> complete(static_cast<std::size_t>(total), false);
  int first_missing = range.first;
  if (s.resume) {
    for (int i = range.first; i <= range.last; ++i) complete[static_cast<std::size_t>(i - range.first)] = std::filesystem::exists(pattern.path(i));
    while (first_missing <= range.last && complete[static_cast<std::size_t>(first_missing - range.first)]) ++first_missing;
    const int kept = static_cast<int>(std::count(complete.begin(), complete.end(), true));
    if (!s.quiet && first_missing > range.last)
      std::fprintf(stderr, "walkthrough: --resume: all %d frames of %d-%d are complete\n", total, range.first, range.last);
    else if (!s.quiet && first_missing == range.first)
      std::fprintf(stderr, "walkthrough: --resume: frame %d is missing, rendering from it (%d later frames kept)\n", first_missing, kept);
    else if (!s.quiet)
      std::fprintf(stderr, "walkthrough: --resume: frames %d-%d are complete, rendering from frame %d (%d frames kept in all)\n",
                   range.first, first_missing - 1, first_missing, kept);
  }

  // A frame is written once its neighbours exist: its flow (EXR) and the filter need them.
  // The neighbours just outside the range are rendered but not written, so that a range's
  // frames equal those of a whole run.
  StreamConfig config;
  config.render_first = std::max(0, first_missing - halo);
  config.render_last = std::min(walk.frame_count() - 1, range.last + halo);
  config.emit_first = first_missing;
  config.emit_last = range.last;
  config.halo = halo;
  config.filter = filtering;
  config.filter_options = filter_options;
  config.flow = write_images && exr;
  config.pool_frames = plan.pool_frames;
  config.output_jobs = plan.output_jobs;
  config.skip = [&](int i) { return complete[static_cast<std::size_t>(i - range.first)]; };
  config.stop = [] { return stop_requested(); };
  // The writers' buffers, reserved once: they are reused frame after frame.
  const AccountedBytes writer(&account, writer_bytes(size.width, size.height, shape.exr, shape.png, shape.video), "the writers' buffers");

  Progress progress(total, s.quiet);
  double trace_seconds = 0, warp_seconds = 0, filter_seconds = 0;
  std::uint64_t rays = 0;
  std::size_t traced_pixels = 0;
  int keyframes_written = 0, reused = 0, analyses = 0, splits = 0, specular_skipped = 0, at_rest = 0;
  int done = total - static_cast<int>(std::count(complete.begin(), complete.end(), false)) ;
  const int already = done;

  int rendered = 0;  // written or not: with the halo outside the range (the cost of a chunk)
  std::uint64_t all_rays = 0;
  const auto render = [&](int i, StreamFrame& slot) {
    frames.render(i, slot.frame, slot.stats);
    ++rendered;
    all_rays += slot.stats.primary_rays;
  };
  const auto write = [&](const OutputJob& job) {
    const auto t1 = clock_type::now();
    const Frame& f = job.frame->frame;
    const FrameStats& st = job.frame->stats;
    const std::string file = pattern.path(f.index);
    if (video) video->write_frame(job.color());
    if (write_images && exr) {
      FlowPlanes planes(job.buffer->flow);
      ExrWriteOptions eo;
      eo.float_color = s.float_color;
      eo.color = &job.color();
      planes.add_to(eo);
      write_exr(file, f, eo);
    } else if (write_images) {
      PngWriteOptions po;
      po.bits = s.png16 ? 16 : 8;
      po.exposure = s.exposure;
      write_png(file, job.color(), po);
    }
    trace_seconds += st.trace_seconds;
    warp_seconds += st.warp_seconds + st.blend_seconds;
    filter_seconds += job.filter_seconds;
    rays += st.primary_rays;
    traced_pixels += st.traced;
    keyframes_written += st.key ? 1 : 0;
    reused += st.reused ? 1 : 0;
    for (const SegmentAnalysis& a : st.decisions) {
      ++analyses;
      splits += a.split ? 1 : 0;
      specular_skipped += (!a.specular_analysis && !a.camera_at_rest) ? 1 : 0;
      at_rest += a.camera_at_rest ? 1 : 0;
    }
    if (stats) {
      *stats << stats_json(f, st, job, seconds_since(t1)).dump() << '\n' << std::flush;
      if (!*stats) throw Error("--stats '" + s.stats_file + "': cannot write (the disk is full or the file went away)");
    }
    ++done;
    progress.update(done, account.current() + kProgramBaselineBytes, budget);
  };
  FrameStream stream(config, size.width, size.height, account);
  const StreamReport report = stream.run(render, write);
  const int written = done - already;
  if (video && !report.stopped) video->finish();
  progress.finish();
  if (!s.quiet && mode == RenderMode::Hybrid)
    std::fprintf(stderr,
                 "walkthrough: hybrid: %d keyframes and %d derived frames written; %d segment analyses, %d split; "
                 "specular analysis skipped in %d (no view-dependent pixel in view); camera at rest in %d (%d frames reused)\n",
                 keyframes_written, written - keyframes_written, analyses, splits, specular_skipped, at_rest, reused);
  if (!s.quiet) {
    std::fprintf(stderr,
                 "walkthrough: %d frames, trace %.3f s/frame, warp+blend %.3f s/frame, filter %.3f s/frame, %.1f %% of pixels traced, "
                 "%.2f M primary rays/s\n"
                 "  stages busy (s): source %.2f (keyframe trace %.2f on its own thread), filter+flow %.2f, output %.2f; "
                 "source waited %.2f for a free frame; wall %.2f\n"
                 "  memory: peak accounted %s + program %s of the budget %s; peak RSS %s\n",
                 written, written ? trace_seconds / written : 0.0, written ? warp_seconds / written : 0.0,
                 written ? filter_seconds / written : 0.0,
                 written ? 100.0 * static_cast<double>(traced_pixels) / (static_cast<double>(written) * size.width * size.height) : 0.0,
                 trace_seconds > 0 ? static_cast<double>(rays) / trace_seconds * 1e-6 : 0.0, report.source_busy,
                 frames.keyframe_busy_seconds(), report.filter_busy, report.output_busy, report.source_waited, report.wall,
                 format_bytes(account.peak()).c_str(), format_bytes(kProgramBaselineBytes).c_str(), format_bytes(budget).c_str(),
                 format_bytes(peak_rss_bytes()).c_str());
  }
  if (!s.quiet)
    std::fprintf(stderr, "walkthrough: range %d-%d: %d frames rendered for %d of the range, %llu primary rays in whole-frame traces (keyframes, trace and reference frames)\n", range.first,
                 range.last, rendered, written, static_cast<unsigned long long>(all_rays));
  if (report.stopped) {
    std::fprintf(stderr, "walkthrough: stopped by signal %d after %d whole frames\n", stop_signal(), written);
    return 128 + stop_signal();
  }
  return 0;
}
}  // namespace

void add_render_command(CLI::App& app, int* status) {
  auto settings = std::make_shared<RenderSettings>();
  CLI::App* cmd = app.add_subcommand("render", "Render a walkthrough to an image sequence");
  RenderSettings& s = *settings;
  cmd->add_option("--scene", s.scene, "atrium, cornell, or an OBJ file")->capture_default_str();
  cmd->add_option("--scale", s.scale, "OBJ: scale to metres (the conference room needs 0.003)")->capture_default_str()->check(CLI::PositiveNumber)->check(finite_number());
  cmd->add_option("--up", s.up, "OBJ: up axis")->capture_default_str()->check(CLI::IsMember({"y", "z"}));
  cmd->add_option("--path", s.path_file, "camera path (JSON); default: the scene's own, or a walk inside its bounds");
  cmd->add_option("--length", s.length, "resample the path to N frames")->check(CLI::Range(2, 100000000));
  cmd->add_option("--repeat", s.repeat, "play the path K times, forth and back")->capture_default_str()->check(CLI::Range(1, 1000000));
  CLI::Option* frames_option = cmd->add_option("--frames", s.frames, "frames A-B, 0-based and inclusive (default: all)");
  cmd->add_option("--chunk", s.chunk, "render farms: the i-th of N ranges of whole keyframe segments, 1-based, e.g. 2/3")->excludes(frames_option);
  cmd->add_option("--size", s.size, "image size WxH")->capture_default_str();
  cmd->add_option("--mode", s.mode, "hybrid (AQM-guided keyframes and re-tracing), fixed (keyframes every N, warped in-betweens), trace (1 sample per pixel), reference (adaptive supersampling)")->capture_default_str()->check(CLI::IsMember({"trace", "reference", "fixed", "hybrid"}));
  cmd->add_option("--key-every", s.key_every, "initial keyframe spacing N (fixed and hybrid): keyframes at 0, N, 2N, ... and the last frame")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--split-share", s.split_share, "hybrid: split a segment when more of its unmasked pixels are above 1 JND")->capture_default_str()->check(CLI::Range(0.0, 1.0))->check(finite_number());
  cmd->add_option("--object-share", s.object_share, "hybrid: re-trace a view-dependent object with more of its pixels above 1 JND")->capture_default_str()->check(CLI::Range(0.0, 1.0))->check(finite_number());
  cmd->add_option("--min-group", s.min_group, "hybrid: ... or an 8-connected group of this many pixels above 2 JND")->capture_default_str()->check(CLI::Range(1, 100000000));
  cmd->add_option("--ppd", s.ppd, "metric: pixels per degree")->capture_default_str()->check(CLI::PositiveNumber)->check(finite_number());
  cmd->add_option("--fps", s.fps, "metric and playback: frames per second (default: the path's, 30 for the built-in paths)")->check(CLI::PositiveNumber)->check(finite_number());
  cmd->add_option("--peak", s.peak, "metric: display peak luminance in cd/m^2")->capture_default_str()->check(CLI::PositiveNumber)->check(finite_number());
  cmd->add_option("--tracking", s.tracking, "metric: eye tracking, pursuit, none or conservative")->capture_default_str()->check(CLI::IsMember({"pursuit", "none", "conservative"}));
  cmd->add_option("--memory", s.memory, "memory budget (e.g. 256M, 2G): the run is planned to fit, and refused before any work when it cannot")->capture_default_str();
  cmd->add_option("--threads", s.threads, "threads (0 = all cores)")->capture_default_str()->check(CLI::Range(0, 1024));
  cmd->add_option("--out", s.out, "output PATTERN with %04d or ####; .exr or .png")->capture_default_str()->each([&s](const std::string&) { s.out_given = true; });
  cmd->add_option("--pipe", s.pipe, "stream the frames to stdout: y4m (4:4:4 8-bit full range), rgb24 or rgb48le")->check(CLI::IsMember({"y4m", "rgb24", "rgb48le"}));
  cmd->add_flag("--y4m-420", s.y4m420, "y4m as 4:2:0 (even sizes only)");
  cmd->add_option("--encode", s.encode, "encode with ffmpeg into FILE (e.g. out.mp4; H.264)");
  cmd->add_flag("--no-filter", s.no_filter, "no motion-compensated antialiasing (it is never applied in reference mode)");
  cmd->add_option("--filter-sigma-space", s.sigma_space, "filter: Gaussian width in pixels (5 taps)")->capture_default_str()->check(CLI::Range(0.05, 10.0))->check(finite_number());
  cmd->add_option("--filter-sigma-time", s.sigma_time, "filter: Gaussian width in frames (9 taps along the flow)")->capture_default_str()->check(CLI::Range(0.05, 100.0))->check(finite_number());
  cmd->add_flag("--float", s.float_color, "EXR colour as float instead of half");
  cmd->add_flag("--png16", s.png16, "16-bit PNG instead of 8-bit");
  cmd->add_option("--exposure", s.exposure, "display exposure (PNG output and the metric)")->capture_default_str()->check(CLI::PositiveNumber)->check(finite_number());
  cmd->add_option("--stats", s.stats_file, "per-frame statistics as JSON lines");
  cmd->add_flag("--resume", s.resume, "keep the frames whose files exist; render the rest (and the neighbours they need)");
  cmd->add_flag("--quiet", s.quiet, "no progress line or summary");
  cmd->callback([settings, status] { *status = run_render(*settings); });
}

}  // namespace wt
