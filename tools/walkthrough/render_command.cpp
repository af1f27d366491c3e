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
#include "tools/walkthrough/frame_source.hpp"
#include "tools/walkthrough/options.hpp"
#include "tools/walkthrough/progress.hpp"
#include "tools/walkthrough/signals.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <deque>
#include <unistd.h>
#include <memory>

namespace wt {

namespace {
using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t) { return std::chrono::duration<double>(clock_type::now() - t).count(); }

int run_render(const RenderSettings& s) {
  const ImageSize size = parse_size(s.size);
  const OutputPattern pattern(s.out);
  const RenderMode mode = parse_mode(s.mode);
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

  MemoryAccount account;
  TraceOptions topt;
  topt.threads = s.threads;
  const Tracer tracer(source.scene, topt, &account);
  if (!s.quiet)
    std::fprintf(stderr, "walkthrough: scene '%s', %zu triangles, %zu objects; frames %d-%d of %d at %dx%d, mode %s\n"
                         "  scene %.2f s, BVH + light setup %.2f s (BVH %.1f MiB, build peak %.1f MiB), %d light samples\n",
                 source.scene.name.c_str(), source.scene.triangle_count(), source.scene.objects.size(), range.first,
                 range.last, walk.frame_count(), size.width, size.height, s.mode.c_str(), load_seconds,
                 tracer.setup_seconds(), static_cast<double>(tracer.embree().bytes()) / (1 << 20),
                 static_cast<double>(tracer.embree().build_peak_bytes()) / (1 << 20), tracer.light_sample_count());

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
  PlanOptions plan;
  plan.key_every = s.key_every;
  plan.split_share = s.split_share;
  plan.object_share = s.object_share;
  plan.min_group = s.min_group;
  ViewingConditions viewing;
  viewing.ppd = s.ppd;
  viewing.fps = s.fps > 0 ? s.fps : walk.path().fps();  // the path's rate unless --fps says otherwise
  viewing.peak_luminance = s.peak;
  viewing.exposure = s.exposure;
  viewing.tracking = parse_tracking(s.tracking);
  validate(viewing);
  if (mode == RenderMode::Hybrid && !s.quiet) std::fprintf(stderr, "  metric: %s\n", describe(viewing).c_str());
  FrameSource frames(mode, walk, tracer, size.width, size.height, s.key_every, plan, viewing);
  const int total = range.last - range.first + 1;
  Progress progress(total, s.quiet);
  double trace_seconds = 0, warp_seconds = 0;
  std::uint64_t rays = 0;
  std::size_t traced_pixels = 0;
  int keyframes_written = 0, reused = 0, analyses = 0, splits = 0, specular_skipped = 0, at_rest = 0;
  int done = 0;
  const bool exr = pattern.format() == ImageFormat::Exr;

  // --resume: frames whose files exist are complete (files appear only by rename). Work
  // restarts at the first missing one, with the halo of neighbours it needs; complete
  // files after it are left as they are.
  std::vector<bool> complete(static_cast<std::size_t>(total), false);
  int first_missing = range.first;
  if (s.resume) {
    for (int i = range.first; i <= range.last; ++i) complete[static_cast<std::size_t>(i - range.first)] = std::filesystem::exists(pattern.path(i));
    while (first_missing <= range.last && complete[static_cast<std::size_t>(first_missing - range.first)]) ++first_missing;
    if (!s.quiet) std::fprintf(stderr, "walkthrough: --resume: frames %d-%d are complete, rendering from frame %d\n", range.first, first_missing - 1, first_missing);
  }
  // A frame is written once its neighbours exist: its flow to the previous and the next
  // frame (EXR) needs their cameras and depths. The neighbours just outside the range are
  // rendered but not written, so that a range's frames equal those of a whole run.
  struct Rendered {
    Frame frame;
    FrameStats stats;
  };
  // The filter needs 4 frames on each side (its 9 temporal taps); the flow alone needs 1.
  const bool filtering = !s.no_filter && mode != RenderMode::Reference;
  FilterOptions filter_options;
  filter_options.sigma_space = s.sigma_space;
  filter_options.sigma_time = s.sigma_time;
  filter_options.threads = s.threads > 0 ? s.threads : 2;
  validate(filter_options);
  const int halo = filtering ? filter_options.temporal_taps / 2 : 1;
  std::deque<Rendered> window;  // consecutive frames, at most 2 halo + 1
  FilterWorkspace filter_workspace;
  Plane<V3f> filtered;
  double filter_seconds = 0;
  auto neighbour = [&](int index) -> const Frame* {
    for (const Rendered& r : window)
      if (r.frame.index == index) return &r.frame;
    return nullptr;
  };
  auto emit = [&](const Rendered& r) {
    if (complete[static_cast<std::size_t>(r.frame.index - range.first)]) {
      ++done;
      return;
    }
    const auto t1 = clock_type::now();
    const std::string file = pattern.path(r.frame.index);
    const Frame* before = neighbour(r.frame.index - 1);
    const Frame* after = neighbour(r.frame.index + 1);
    // The written colour: filtered along the flow, or as rendered.
    const Plane<V3f>* color = &r.frame.color;
    double filtered_in = 0;
    if (filtering) {
      const auto tf = clock_type::now();
      std::vector<const Frame*> taps;
      for (int k = -halo; k <= halo; ++k) taps.push_back(neighbour(r.frame.index + k));
      filter_frame(taps, halo, filter_options, filtered, &filter_workspace);
      color = &filtered;
      filtered_in = seconds_since(tf);
      filter_seconds += filtered_in;
    }
    if (video) video->write_frame(*color);
    if (write_images && exr) {
      const FrameFlow flow = frame_flow(r.frame.camera, r.frame.depth, before ? &before->camera : nullptr,
                                        before ? &before->depth : nullptr, after ? &after->camera : nullptr,
                                        after ? &after->depth : nullptr);
      FlowPlanes planes(flow);
      ExrWriteOptions eo;
      eo.float_color = s.float_color;
      planes.add_to(eo);
      if (filtering) {
        Frame out = r.frame;  // the G-buffer as rendered, the colour as filtered
        out.color = *color;
        write_exr(file, out, eo);
      } else {
        write_exr(file, r.frame, eo);
      }
    } else if (write_images) {
      PngWriteOptions po;
      po.bits = s.png16 ? 16 : 8;
      po.exposure = s.exposure;
      write_png(file, *color, po);
    }
    const FrameStats& st = r.stats;
    trace_seconds += st.trace_seconds;
    warp_seconds += st.warp_seconds + st.blend_seconds;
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
      nlohmann::json j = {{"frame", r.frame.index},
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
                            {"filter", filtered_in},
                            {"aqm", st.aqm_seconds},
                            {"output", seconds_since(t1)}}}};
      if (st.segment) j["segment"] = analysis_json(*st.segment);
      if (!st.decisions.empty()) {
        j["decisions"] = nlohmann::json::array();
        for (const SegmentAnalysis& a : st.decisions) j["decisions"].push_back(analysis_json(a));
      }
      *stats << j.dump() << '\n' << std::flush;
    }
    ++done;
    progress.update(done);
  };
  const int from = std::max(0, first_missing - halo), to = std::min(walk.frame_count() - 1, range.last + halo);
  int next_to_emit = first_missing;
  int rendered = 0;  // written or not: with the halo outside the range (the cost of a chunk)
  std::uint64_t all_rays = 0;
  for (int i = from; i <= to && !stop_requested(); ++i) {
    FrameStats st;
    Frame f = frames.render(i, st);
    ++rendered;
    all_rays += st.primary_rays;
    window.push_back(Rendered{std::move(f), st});
    // Frame i - halo now has all its neighbours (or the walkthrough's end).
    while (next_to_emit <= range.last && next_to_emit <= i - halo) {
      for (const Rendered& r : window)
        if (r.frame.index == next_to_emit) emit(r);
      ++next_to_emit;
    }
    while (!window.empty() && window.front().frame.index < next_to_emit - halo) window.pop_front();
  }
  // The walkthrough's last frames have no successors to wait for.
  while (!stop_requested() && next_to_emit <= range.last && to == walk.frame_count() - 1) {
    for (const Rendered& r : window)
      if (r.frame.index == next_to_emit) emit(r);
    ++next_to_emit;
  }
  if (video && !stop_requested()) video->finish();
  progress.finish();
  if (!s.quiet && mode == RenderMode::Hybrid)
    std::fprintf(stderr,
                 "walkthrough: hybrid: %d keyframes and %d derived frames written; %d segment analyses, %d split; "
                 "specular analysis skipped in %d (no view-dependent pixel in view); camera at rest in %d (%d frames reused)\n",
                 keyframes_written, done - keyframes_written, analyses, splits, specular_skipped, at_rest, reused);
  if (!s.quiet) {
    const double per = done ? trace_seconds / done : 0;
    std::fprintf(stderr,
                 "walkthrough: %d frames, trace %.3f s/frame, warp+blend %.3f s/frame, filter %.3f s/frame, %.1f %% of pixels traced, "
                 "%.2f M primary rays/s; peak accounted %.1f MiB, peak RSS %.1f MiB\n",
                 done, per, done ? warp_seconds / done : 0.0, done ? filter_seconds / done : 0.0,
                 done ? 100.0 * static_cast<double>(traced_pixels) / (static_cast<double>(done) * size.width * size.height) : 0.0,
                 trace_seconds > 0 ? static_cast<double>(rays) / trace_seconds * 1e-6 : 0.0,
                 static_cast<double>(account.peak()) / (1 << 20), static_cast<double>(peak_rss_bytes()) / (1 << 20));
  }
  if (!s.quiet)
    std::fprintf(stderr, "walkthrough: range %d-%d: %d frames rendered for %d of the range, %llu primary rays in whole-frame traces (keyframes, trace and reference frames)\n", range.first,
                 range.last, rendered, done, static_cast<unsigned long long>(all_rays));
  if (stop_requested()) {
    std::fprintf(stderr, "walkthrough: stopped by signal %d after %d whole frames\n", stop_signal(), done);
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
  cmd->add_option("--scale", s.scale, "OBJ: scale to metres (the conference room needs 0.003)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--up", s.up, "OBJ: up axis")->capture_default_str()->check(CLI::IsMember({"y", "z"}));
  cmd->add_option("--path", s.path_file, "camera path (JSON); default: the scene's own, or a walk inside its bounds");
  cmd->add_option("--length", s.length, "resample the path to N frames")->check(CLI::Range(2, 100000000));
  cmd->add_option("--repeat", s.repeat, "play the path K times, forth and back")->capture_default_str()->check(CLI::Range(1, 1000000));
  CLI::Option* frames_option = cmd->add_option("--frames", s.frames, "frames A-B, 0-based and inclusive (default: all)");
  cmd->add_option("--chunk", s.chunk, "render farms: the i-th of N ranges of whole keyframe segments, 1-based, e.g. 2/3")->excludes(frames_option);
  cmd->add_option("--size", s.size, "image size WxH")->capture_default_str();
  cmd->add_option("--mode", s.mode, "hybrid (AQM-guided keyframes and re-tracing), fixed (keyframes every N, warped in-betweens), trace (1 sample per pixel), reference (adaptive supersampling)")->capture_default_str()->check(CLI::IsMember({"trace", "reference", "fixed", "hybrid"}));
  cmd->add_option("--key-every", s.key_every, "initial keyframe spacing N (fixed and hybrid): keyframes at 0, N, 2N, ... and the last frame")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--split-share", s.split_share, "hybrid: split a segment when more of its unmasked pixels are above 1 JND")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--object-share", s.object_share, "hybrid: re-trace a view-dependent object with more of its pixels above 1 JND")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--min-group", s.min_group, "hybrid: ... or an 8-connected group of this many pixels above 2 JND")->capture_default_str()->check(CLI::Range(1, 100000000));
  cmd->add_option("--ppd", s.ppd, "metric: pixels per degree")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--fps", s.fps, "metric and playback: frames per second (default: the path's, 30 for the built-in paths)")->check(CLI::PositiveNumber);
  cmd->add_option("--peak", s.peak, "metric: display peak luminance in cd/m^2")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--tracking", s.tracking, "metric: eye tracking, pursuit, none or conservative")->capture_default_str()->check(CLI::IsMember({"pursuit", "none", "conservative"}));
  cmd->add_option("--threads", s.threads, "threads (0 = all cores)")->capture_default_str()->check(CLI::Range(0, 1024));
  cmd->add_option("--out", s.out, "output PATTERN with %04d or ####; .exr or .png")->capture_default_str()->each([&s](const std::string&) { s.out_given = true; });
  cmd->add_option("--pipe", s.pipe, "stream the frames to stdout: y4m (4:4:4 8-bit full range), rgb24 or rgb48le")->check(CLI::IsMember({"y4m", "rgb24", "rgb48le"}));
  cmd->add_flag("--y4m-420", s.y4m420, "y4m as 4:2:0 (even sizes only)");
  cmd->add_option("--encode", s.encode, "encode with ffmpeg into FILE (e.g. out.mp4; H.264)");
  cmd->add_flag("--no-filter", s.no_filter, "no motion-compensated antialiasing (it is never applied in reference mode)");
  cmd->add_option("--filter-sigma-space", s.sigma_space, "filter: Gaussian width in pixels (5 taps)")->capture_default_str()->check(CLI::Range(0.05, 10.0));
  cmd->add_option("--filter-sigma-time", s.sigma_time, "filter: Gaussian width in frames (9 taps along the flow)")->capture_default_str()->check(CLI::Range(0.05, 100.0));
  cmd->add_flag("--float", s.float_color, "EXR colour as float instead of half");
  cmd->add_flag("--png16", s.png16, "16-bit PNG instead of 8-bit");
  cmd->add_option("--exposure", s.exposure, "display exposure (PNG output and the metric)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--stats", s.stats_file, "per-frame statistics as JSON lines");
  cmd->add_flag("--resume", s.resume, "keep the frames whose files exist; render the rest (and the neighbours they need)");
  cmd->add_flag("--quiet", s.quiet, "no progress line or summary");
  cmd->callback([settings, status] { *status = run_render(*settings); });
}

}  // namespace wt
