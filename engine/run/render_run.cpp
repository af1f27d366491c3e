#include "engine/run/render_run.hpp"

#include "budgets/byte_size.hpp"
#include "budgets/memory_account.hpp"
#include "budgets/memory_plan.hpp"
#include "engine/filter/coverage_antialiasing.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/frame/subpixel_pattern.hpp"
#include "engine/plan/chunk_range.hpp"
#include "engine/run/flow_planes.hpp"
#include "engine/run/frame_stats_json.hpp"
#include "engine/run/run_fingerprint.hpp"
#include "engine/run/run_memory.hpp"
#include "engine/stream/frame_stream.hpp"
#include "engine/texture/retexture.hpp"
#include "engine/texture/texture_maps.hpp"
#include "engine/trace/embree_scene.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/util/error.hpp"
#include "engine/util/parallel.hpp"
#include "engine/util/timing.hpp"
#include "io/atomic_file.hpp"
#include "io/exr_io.hpp"
#include "io/light_cache_folder.hpp"
#include "io/output_pattern.hpp"
#include "io/png_io.hpp"
#include "io/scene_source.hpp"
#include "io/video_stream.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

namespace wt {

// The tracer's primary rays and shading at the reference's sub-pixel positions, as the
// coverage antialiasing asks for them.
CoverageSampler coverage_sampler(const Tracer& tracer) {
  CoverageSampler s;
  s.intersect = [&tracer](const Camera& c, std::span<const V2d> p,
                          std::span<PrimaryHit> h) { tracer.intersect(c, p, h); };
  s.shade = [&tracer](const Camera& c, std::span<const V2d> p, float spacing,
                      std::span<V3f> out) { tracer.shade(c, p, spacing, out); };
  s.visible = [&tracer](const Camera& c, std::span<const V2d> p,
                        std::span<PrimaryHit> h) { tracer.visible_surfaces(c, p, h); };
  s.offsets = reference_subpixel_pattern().offsets;
  return s;
}

namespace {

std::unique_ptr<VideoSink> open_video(const RunOptions& o, double fps, float exposure) {
  switch (o.video) {
    case VideoKind::None: return nullptr;
    case VideoKind::Y4m:
      std::fflush(stdout);
      return std::make_unique<Y4mWriter>(STDOUT_FILENO, o.width, o.height, fps, exposure,
                                         o.y4m_420 ? Chroma::C420 : Chroma::C444);
    case VideoKind::Rgb24:
    case VideoKind::Rgb48le:
      std::fflush(stdout);
      return std::make_unique<RawVideoWriter>(STDOUT_FILENO, o.width, o.height, exposure,
                                              o.video == VideoKind::Rgb24
                                                  ? RawVideoWriter::Format::Rgb24
                                                  : RawVideoWriter::Format::Rgb48le);
    case VideoKind::Encode:
      return std::make_unique<EncoderProcess>(o.video_file, o.width, o.height, fps,
                                              exposure);
  }
  return nullptr;
}

}  // namespace

struct RenderRun::State {
  // First, so that it outlives every stage: the run's --threads caps the process's
  // worker pool (the loops, Embree's builds) for the run's life.
  std::optional<WorkerPool> pool;
  // The folders this run created for its frames, deepest first: removed again when they
  // are still empty at the end (a run that failed or stopped before its first frame).
  std::vector<std::filesystem::path> created_folders;
  ~State() {
    forget_folders_on_abort();
    std::error_code ec;
    for (const auto& folder : created_folders)
      if (std::filesystem::is_empty(folder, ec)) std::filesystem::remove(folder, ec);
  }
  RunOptions o;
  std::optional<OutputPattern> pattern;
  bool write_images = false, exr = false;
  bool flow = false;                               // EXR frames with their pixel flow
  Antialiasing antialiasing = Antialiasing::None;  // what the frames get
  int halo = 1;
  std::unique_ptr<std::ofstream> stats;
  SceneSource source;
  std::unique_ptr<Walkthrough> walk;
  FilterOptions filter_options;
  RenderShapeInputs shape;
  MemoryPlan memory;
  std::unique_ptr<MemoryAccount> account;
  std::unique_ptr<AccountedBytes> scene_bytes, lighting_bytes, lighting_setup_bytes;
  std::unique_ptr<LightCacheFolder> light_cache;  // before the tracer that uses it
  std::unique_ptr<Tracer> tracer;
  ViewingConditions viewing;
  FrameSelection selection;  // the frames to write
  std::vector<bool>
      complete;  // of first..last: on disk already (resume), or not selected
  RunFingerprint fingerprint;
  RunSetup setup;
};

namespace {

std::map<std::string, std::string> frame_metadata(const RunFingerprint& run,
                                                  const FrameStats& fs) {
  char traced[32];
  std::snprintf(
      traced, sizeof(traced), "%.4f",
      fs.pixels ? static_cast<double>(fs.traced) / static_cast<double>(fs.pixels) : 1.0);
  return {{kFingerprintKey, run.hash},
          {kRunKey, run.text},
          {kKindKey, fs.key ? "key" : "derived"},
          {kTracedKey, traced}};
}

// The string metadata of a frame file already on disk; empty when it has none or cannot
// be read (a file of another program, or a damaged one: it is rendered again).
std::map<std::string, std::string> frame_text(const std::string& path, bool exr) {
  try {
    return exr ? read_exr_text(path) : read_png_text(path);
  } catch (const Error&) {
    return {};
  }
}

}  // namespace

RenderRun::RenderRun(const RunOptions& options, const SetupHooks& stages)
    : state_(std::make_unique<State>()) {
  state_->pool.emplace(options.threads);
  const auto begins = [&](const char* what) {
    if (stages.begins) stages.begins(what);
  };
  const auto ends = [&](const char* what, double seconds) {
    if (stages.ends) stages.ends(what, seconds);
  };
  State& st = *state_;
  st.o = options;
  st.o.placement.key_every =
      st.o.key_every;  // one spacing for the source and the recursion
  const RunOptions& o = st.o;
  if (!o.out_pattern.empty()) st.pattern.emplace(o.out_pattern);
  st.write_images = st.pattern.has_value();
  if (o.resume && o.video != VideoKind::None)
    throw UsageError(
        "--resume with --pipe or --encode: the encoder would get only the missing "
        "frames. "
        "Render the images with --out ... --resume, then encode them "
        "(ffmpeg -i out/%04d.png out.mp4)");
  if (o.resume && !st.write_images)
    throw UsageError("--resume needs image files (--out) to resume from");
  if (o.video == VideoKind::Encode) check_writable_folder(o.video_file);
  // Report an unwritable output before any work; create the folder when it is missing.
  if (st.write_images) {
    const auto folder = std::filesystem::path(st.pattern->path(0)).parent_path();
    std::error_code ec;
    for (auto f = folder; !f.empty() && !std::filesystem::exists(f, ec);
         f = f.parent_path())
      st.created_folders.push_back(f);
    if (!st.created_folders.empty()) {
      std::filesystem::create_directories(folder, ec);
      std::vector<std::string> paths;
      for (const auto& f : st.created_folders) paths.push_back(f.string());
      remove_folders_on_abort(paths);  // a second Ctrl-C leaves no empty folder either
    }
    check_writable_folder(st.pattern->path(0));
  }
  if (!o.stats_file.empty()) {
    // A resumed run adds its frames' lines to those of the runs before it.
    st.stats = std::make_unique<std::ofstream>(
        o.stats_file, o.resume ? std::ios::out | std::ios::app : std::ios::out);
    if (!*st.stats)
      throw Error("--stats '" + o.stats_file + "': cannot open for writing");
  }

  const auto load_start = Clock::now();
  begins("loading the scene and the path");
  st.source = load_scene(o.scene, o.obj, o.path_file);
  st.walk = std::make_unique<Walkthrough>(st.source.path, o.length, o.repeat);
  const Walkthrough& walk = *st.walk;
  FrameSelection selection = o.frames;
  if (o.chunk_count > 0) {
    const ChunkRange c = chunk_range(KeySpacing(walk.frame_count(), o.key_every),
                                     ChunkIndex{o.chunk_index, o.chunk_count});
    selection = FrameSelection::range(c.first, c.last);
  }
  // Throws past the last frame. Frames are walked with contains(), never listed: a
  // walkthrough of any length holds one bit a frame (`complete`).
  const int first = selection.first_frame(walk.frame_count()),
            last = selection.last_frame(walk.frame_count());
  st.selection = selection;
  int count = 0;
  for (int i = first; i <= last; ++i) count += selection.contains(i) ? 1 : 0;
  st.setup.selected = count;
  st.setup.selection = count == last - first + 1
                           ? std::to_string(first) + "-" + std::to_string(last)
                           : selection.text();
  const double load_seconds = seconds_since(load_start);
  ends("loading the scene and the path", load_seconds);

  st.viewing = o.viewing;
  if (!(st.viewing.fps > 0))
    st.viewing.fps = walk.path().fps();  // the path's rate unless --fps says otherwise
  validate(st.viewing);
  st.fingerprint = run_fingerprint(o, st.viewing.fps);
  st.exr = st.write_images && st.pattern->format() == ImageFormat::Exr;
  st.flow = st.exr && o.exr_channels == ExrChannels::All;
  scan_existing_frames(first, last);
  if (st.setup.nothing_to_do) {
    fill_setup(first, last, load_seconds);
    return;  // a finished range: no memory plan, no BVH, no lighting
  }

  st.antialiasing = effective_antialiasing(o.antialiasing, o.mode);
  TraceOptions topt;
  topt.threads = o.threads;
  st.filter_options.sigma_space = o.sigma_space;
  st.filter_options.sigma_time = o.sigma_time;
  st.filter_options.threads = o.threads > 0 ? o.threads : 2;
  // The tracer prefilters patterns (TraceOptions::prefilter_textures): the filter passes
  // them through.
  st.filter_options.antialiased_objects =
      antialiased_texture_objects(st.source.scene, topt.prefilter_textures);
  validate(st.filter_options);
  st.halo = run_halo(st.antialiasing, st.flow);

  // The memory plan, first without the tracer's lighting (refused before the BVH is
  // built), then with it (refused before the first frame).
  RenderShapeInputs& shape = st.shape;
  shape.mode = o.mode;
  shape.width = o.width;
  shape.height = o.height;
  shape.antialiasing = o.antialiasing;
  shape.key_every = o.key_every;
  shape.exr = st.exr;
  shape.flow = st.flow;
  shape.png = st.write_images && !st.exr;
  shape.video = o.video != VideoKind::None;
  shape.scene = &st.source.scene;
  shape.lighting_bytes = static_cast<std::int64_t>(
      Tracer::lighting_bytes_upper_bound(st.source.scene, topt));
  shape.lighting_setup_bytes = static_cast<std::int64_t>(
      Tracer::lighting_setup_bytes_upper_bound(st.source.scene, topt));
  topt.texture_cache_bytes =
      static_cast<std::size_t>(texture_cache_bytes(o.memory_budget));
  shape.texture_bytes = texture_plan_bytes(st.source.scene, topt);
  shape.stats = !o.stats_file.empty();
  st.memory = plan_memory(render_shape(shape), o.memory_budget);
  require_budget(st.memory,
                 o.memory_budget);  // before any work: nothing is built or traced yet
  st.account = std::make_unique<MemoryAccount>(o.memory_budget - kProgramBaselineBytes);
  st.scene_bytes = std::make_unique<AccountedBytes>(
      st.account.get(), static_cast<std::int64_t>(st.source.scene.bytes()), "the scene");
  st.lighting_bytes = std::make_unique<AccountedBytes>(
      st.account.get(), shape.lighting_bytes, "the light samples and indirect light");
  st.lighting_setup_bytes = std::make_unique<AccountedBytes>(
      st.account.get(),
      std::max<std::int64_t>(0, shape.lighting_setup_bytes - shape.lighting_bytes),
      "the lighting's set-up");
  if (!o.light_cache.empty()) {
    st.light_cache = std::make_unique<LightCacheFolder>(o.light_cache);
    topt.light_cache = st.light_cache.get();
  }
  begins("building the BVH and the lighting");
  st.tracer = std::make_unique<Tracer>(
      st.source.scene, topt,
      st.account.get());  // the BVH is counted by Embree's memory monitor
  ends("building the BVH and the lighting", st.tracer->setup_seconds());
  st.lighting_setup_bytes.reset();  // its work buffers are gone: the frames may use them

  fill_setup(first, last, load_seconds);
}

// Which frames of the range are on disk and were made by this run's options (files
// appear only by rename, so an existing one is whole). With --resume those are kept and
// the rest rendered; without it, existing files are overwritten, or refused with
// --no-overwrite before any work.
void RenderRun::scan_existing_frames(int first, int last) {
  State& st = *state_;
  const RunOptions& o = st.o;
  RunSetup& setup = st.setup;
  setup.fingerprint = st.fingerprint.hash;
  // Frames between the selected ones count as complete: nothing writes them.
  st.complete.assign(static_cast<std::size_t>(last - first + 1), true);
  for (int i = first; i <= last; ++i)
    if (st.selection.contains(i))
      st.complete[static_cast<std::size_t>(i - first)] = false;
  if (!st.write_images) return;
  std::string first_existing;
  for (int i = first; i <= last; ++i) {
    if (!st.selection.contains(i)) continue;
    const std::string path = st.pattern->path(i);
    if (!std::filesystem::exists(path)) continue;
    ++setup.existing;
    if (first_existing.empty()) first_existing = path;
    if (!o.resume) continue;
    const auto text = frame_text(path, st.exr);
    const auto fp = text.find(kFingerprintKey);
    if (fp != text.end() && fp->second == st.fingerprint.hash) {
      st.complete[static_cast<std::size_t>(i - first)] = true;
      continue;
    }
    if (fp == text.end()) {
      ++setup.unmarked;
      continue;
    }
    ++setup.other_run;
    if (setup.differences.empty()) {
      const auto run = text.find(kRunKey);
      setup.differences = fingerprint_differences(
          run == text.end() ? std::string() : run->second, st.fingerprint.text);
      setup.first_other_run = i;
    }
  }
  if (!o.resume && !o.overwrite && setup.existing > 0)
    throw UsageError("--no-overwrite: " + std::to_string(setup.existing) +
                     " frames of the range exist already (the first is '" +
                     first_existing +
                     "'); --resume keeps those this run would make, --overwrite "
                     "replaces them");
  setup.kept =
      static_cast<int>(std::count(st.complete.begin(), st.complete.end(), true)) -
      (last - first + 1 - setup.selected);
  setup.nothing_to_do = o.resume && setup.kept == setup.selected;
}

void RenderRun::fill_setup(int first, int last, double load_seconds) {
  State& st = *state_;
  const RunOptions& o = st.o;
  RunSetup& setup = st.setup;
  setup.scene_name = st.source.scene.name;
  setup.light = st.source.light.note;
  setup.triangles = st.source.scene.triangle_count();
  setup.objects = st.source.scene.objects.size();
  setup.first = first;
  setup.last = last;
  setup.frame_count = st.walk->frame_count();
  setup.load_seconds = load_seconds;
  if (st.tracer) {
    setup.tracer_seconds = st.tracer->setup_seconds();
    setup.bvh_bytes = st.tracer->embree().bytes();
    setup.bvh_build_peak_bytes = st.tracer->embree().build_peak_bytes();
    setup.light_samples = st.tracer->light_sample_count();
    setup.light_cache = st.tracer->light_cache_report();
    if (const TextureMaps* maps = st.tracer->texture_maps()) {
      std::size_t loaded = 0;
      for (std::size_t k = 0; k < maps->size(); ++k) loaded += maps->loaded(k);
      setup.textures = std::to_string(loaded) + " of " + std::to_string(maps->size()) +
                       " map_Kd images read, " +
                       format_bytes(static_cast<std::int64_t>(maps->converted_bytes())) +
                       " of texels, converted in " + maps->cache_folder() +
                       ", tile cache " +
                       format_bytes(static_cast<std::int64_t>(maps->cache_bytes()));
    }
  }
  setup.plan_bytes = st.memory.total();
  setup.pool_frames = st.memory.pool_frames;
  setup.window_frames = st.memory.window_frames;
  setup.keyframes_held = st.memory.keyframes_held;
  setup.keyframes_wanted = st.memory.keyframes_wanted;
  if (o.mode == RenderMode::Hybrid) setup.viewing = describe(st.viewing);
  int first_missing = first;
  while (first_missing <= last &&
         st.complete[static_cast<std::size_t>(first_missing - first)])
    ++first_missing;
  setup.first_missing = first_missing;
}

RenderRun::~RenderRun() = default;
const RunSetup& RenderRun::setup() const { return state_->setup; }
const Walkthrough& RenderRun::walkthrough() const { return *state_->walk; }
const Tracer& RenderRun::tracer() const {
  if (!state_->tracer) throw Error("the range is complete: this run built no tracer");
  return *state_->tracer;
}

RunSummary RenderRun::run(const RunHooks& hooks) {
  State& st = *state_;
  const RunOptions& o = st.o;
  if (st.setup.nothing_to_do) {
    RunSummary done;
    done.first = st.setup.first;
    done.last = st.setup.last;
    done.budget = o.memory_budget;
    return done;
  }
  const Walkthrough& walk = *st.walk;
  const Tracer& tracer = *st.tracer;
  MemoryAccount& account = *st.account;
  const ViewingConditions& viewing = st.viewing;
  const MemoryPlan& plan = st.memory;
  const int first = st.setup.first, last = st.setup.last;
  const int total = st.setup.selected, halo = st.halo;
  const bool exr = st.exr, write_images = st.write_images;
  // The video stream, a stage after the filter like the image files.
  std::unique_ptr<VideoSink> video =
      open_video(o, viewing.fps, static_cast<float>(viewing.exposure));
  const CoverageSampler sampler = coverage_sampler(tracer);
  CoverageOptions coverage_options;
  coverage_options.detection = o.coverage_detection;
  coverage_options.threads = resolve_threads(o.threads);
  PlacementOptions placement = o.placement;
  if (st.antialiasing == Antialiasing::Coverage)
    placement.antialias = [&sampler, coverage_options](
                              const Frame& f, std::span<const Plane<V3f>* const> colors,
                              const Plane<std::uint8_t>& skip,
                              std::span<Plane<V3f>* const> out) {
      coverage_antialias(f, colors, sampler, coverage_options, out, nullptr, &skip);
    };
  placement.threads = o.threads;  // 0: every core
  // The planner's estimate of the derived frames' error is a figure of the stats.
  placement.expected_share = !o.stats_file.empty();
  placement.highlight = [&tracer](std::uint32_t id, const V3f& p, const V3f& n,
                                  std::span<const V3f> eyes, std::span<V3f> highlights) {
    tracer.unshadowed_highlights(id, p, n, eyes, highlights);
  };
  FrameSource frames(o.mode, walk, tracer, o.width, o.height, o.key_every, placement,
                     viewing, &account);
  frames.set_keyframe_shading(o.keyframe_shading);
  frames.set_keyframe_reflections(o.keyframe_shading && o.keyframe_reflections);
  frames.set_middle_shading(o.middle_shading);
  frames.set_trace_edges(o.trace_edges);
  frames.set_traced_from_keyframes(o.traced_from_keyframes);
  frames.set_keyframe_capacity(plan.keyframes_held);
  frames.set_metric_threads(plan.metric_threads);

  // A frame is written once its neighbours exist: its flow (EXR) and the filter need
  // them. The neighbours outside the selection are rendered but not written, so that the
  // selection's frames equal those of a whole run; a gap wider than the neighbours is
  // not rendered (the stream starts again after it).
  StreamConfig config;
  config.halo = halo;
  FilterWorkspace paper_workspace;
  if (st.antialiasing == Antialiasing::Paper) {
    config.filter = [&](std::span<const Frame* const> window, int centre,
                        Plane<V3f>& out) {
      filter_frame(window, centre, st.filter_options, out, &paper_workspace);
      return StreamConfig::FilterReport{};
    };
    config.filter_bytes =
        static_cast<std::int64_t>(filter_working_set_bytes(o.width, o.height));
  } else if (st.antialiasing == Antialiasing::Coverage) {
    config.filter = [&](std::span<const Frame* const> window, int centre,
                        Plane<V3f>& out) {
      CoverageStats cs;
      coverage_antialias(*window[static_cast<std::size_t>(centre)], sampler,
                         coverage_options, out, &cs);
      return StreamConfig::FilterReport{cs.silhouette_pixels, cs.shaded_samples, cs.rays};
    };
    config.filter_bytes =
        static_cast<std::int64_t>(coverage_working_set_bytes(o.width, o.height));
  }
  config.flow = st.flow;
  config.pool_frames = plan.pool_frames;
  config.output_jobs = plan.output_jobs;
  config.skip = [&](int i) { return st.complete[static_cast<std::size_t>(i - first)]; };
  config.stop = hooks.stop;
  // The writers' buffers, reserved once: they are reused frame after frame.
  const AccountedBytes writer(&account,
                              writer_bytes(o.width, o.height, st.shape.exr, st.shape.flow,
                                           st.shape.png, st.shape.video),
                              "the writers' buffers");

  RunSummary r;
  r.first = first;
  r.last = last;
  r.budget = o.memory_budget;
  int done = st.setup.kept;
  const auto render = [&](int i, StreamFrame& slot) {
    frames.render(i, slot.frame, slot.stats);
    ++r.rendered;
    r.all_primary_rays += slot.stats.primary_rays;
  };
  const auto write = [&](const OutputJob& job) {
    const auto t1 = Clock::now();
    const Frame& f = job.frame->frame;
    const FrameStats& fs = job.frame->stats;
    if (video) video->write_frame(job.color());
    if (exr) {
      ExrWriteOptions eo;
      eo.float_color = o.float_color;
      eo.color = &job.color();
      eo.geometry = st.flow;
      std::optional<FlowPlanes> planes;
      if (st.flow) planes.emplace(job.buffer->flow).add_to(eo);
      eo.text = frame_metadata(st.fingerprint, fs);
      write_exr(st.pattern->path(f.index), f, eo);
    } else if (write_images) {
      PngWriteOptions po;
      po.bits = o.png16 ? 16 : 8;
      po.exposure = static_cast<float>(viewing.exposure);
      po.text = frame_metadata(st.fingerprint, fs);
      write_png(st.pattern->path(f.index), job.color(), po);
    }
    if (hooks.frame) hooks.frame(RunFrame{f, job.color(), fs});
    r.trace_seconds += fs.trace_seconds;
    r.warp_seconds += fs.warp_seconds + fs.blend_seconds;
    r.filter_seconds += job.filter_seconds;
    r.aqm_seconds += fs.aqm_seconds;
    r.output_seconds += seconds_since(t1);
    r.primary_rays += fs.primary_rays;
    r.traced_pixels += fs.traced + fs.middle_traced;
    r.from_keyframes += fs.from_keyframes;
    r.from_middle += fs.from_middle;
    r.middle_traced += fs.middle_traced;
    r.secondary_hits += fs.secondary_hits;
    r.secondary_hits_from_keyframes += fs.secondary_hits_from_keyframes;
    r.secondary_hits_from_reflections += fs.secondary_hits_from_reflections;
    r.secondary_hits_from_middle += fs.secondary_hits_from_middle;
    r.keyframes += fs.key ? 1 : 0;
    r.reused += fs.reused ? 1 : 0;
    for (const SegmentAnalysis& a : fs.decisions) {
      ++r.analyses;
      r.splits += a.split ? 1 : 0;
      r.specular_skipped += (!a.specular_analysis && !a.camera_at_rest) ? 1 : 0;
      r.at_rest += a.camera_at_rest ? 1 : 0;
    }
    if (st.stats) {
      nlohmann::json line = frame_stats_json(f, fs, job, seconds_since(t1));
      line["fingerprint"] = st.fingerprint.hash;
      *st.stats << line.dump() << '\n' << std::flush;
      if (!*st.stats)
        throw Error("--stats '" + o.stats_file +
                    "': cannot write (the disk is full or the file went away)");
    }
    ++done;
    ++r.written;
    if (hooks.progress) hooks.progress(done, total, account.current());
  };
  const auto to_write = [&](int i) {
    return !st.complete[static_cast<std::size_t>(i - first)];
  };
  // The last frame any stretch renders: a chunk or a range traces no keyframe past it.
  int render_last = -1;
  for_each_stretch(first, last, to_write, halo, walk.frame_count(),
                   [&](const RenderStretch& stretch) {
                     render_last = std::max(render_last, stretch.render_last);
                     return true;
                   });
  frames.set_last_frame(render_last);
  for_each_stretch(first, last, to_write, halo, walk.frame_count(),
                   [&](const RenderStretch& stretch) {
                     if (hooks.stop && hooks.stop()) {
                       r.stopped = true;
                       return false;
                     }
                     config.render_first = stretch.render_first;
                     config.render_last = stretch.render_last;
                     config.emit_first = stretch.emit_first;
                     config.emit_last = stretch.emit_last;
                     FrameStream stream(config, o.width, o.height, account);
                     const StreamReport report = stream.run(render, write);
                     ++r.stretches;
                     r.source_busy += report.source_busy;
                     r.filter_busy += report.filter_busy;
                     r.output_busy += report.output_busy;
                     r.source_waited += report.source_waited;
                     r.wall += report.wall;
                     r.stopped = report.stopped;
                     return !report.stopped;
                   });
  if (video && !r.stopped) video->finish();
  r.keyframe_busy = frames.keyframe_busy_seconds();
  r.keyframes_traced_again = frames.keyframes_traced_again();
  r.peak_accounted = account.peak();
  return r;
}

RunSummary render_walkthrough(const RunOptions& options, const RunHooks& hooks) {
  RenderRun run(options);
  if (hooks.setup) hooks.setup(run.setup());
  return run.run(hooks);
}

}  // namespace wt
