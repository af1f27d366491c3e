#pragma once
// One render of a walkthrough, as a library call (the engine's entry point; `walkthrough
// render` is a thin command over it): load the scene and its path, plan the memory and
// refuse a budget below the plan before any work, build the tracer, wire the stream
// (source -> filter -> output) and write the frames to image files, a video sink and the
// per-frame statistics. What a run prints for people is the caller's: the hooks hand it
// the set-up and the progress, and the summary comes back.
#include "engine/aqm/viewing_conditions.hpp"
#include "engine/frame/frame.hpp"
#include "engine/plan/segment_analysis.hpp"
#include "engine/run/frame_selection.hpp"
#include "engine/run/run_memory.hpp"
#include "engine/stream/frame_source.hpp"
#include "io/obj_reader.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace wt {

class Tracer;

enum class VideoKind { None, Y4m, Rgb24, Rgb48le, Encode };
enum class ExrChannels { All, Color };

struct RunOptions {
  // The scene: a built-in name (atrium, cornell) or an OBJ file, and its camera path
  // (empty: the scene's own, or a walk inside its bounds).
  std::string scene = "atrium";
  ObjOptions obj;
  std::string path_file;
  int length = 0;  // > 0: the path resampled to this many frames
  int repeat = 1;  // the path played forth and back this many times
  // The frames to write (default: all). chunk_count > 0: the chunk_index-th (1-based) of
  // chunk_count ranges of whole keyframe segments instead.
  FrameSelection frames;
  int chunk_index = 0, chunk_count = 0;
  int width = 640, height = 480;
  RenderMode mode = RenderMode::Hybrid;
  int key_every = 25;
  PlacementOptions placement;  // the hybrid's split and re-trace thresholds
  ViewingConditions viewing;   // the metric's; fps <= 0: the path's rate
  int threads = 0;             // 0: all cores
  std::int64_t memory_budget = std::int64_t{1} << 30;
  Antialiasing antialiasing = Antialiasing::Coverage;  // never applied in reference mode
  // Which pixels the coverage antialiasing asks for sub-pixel visibility.
  CoverageDetection coverage_detection = CoverageDetection::Probes;
  float sigma_space = 0.65f, sigma_time = 2.0f;  // the paper's filter
  // Derived frames: the diffuse surfaces that re-traced mirror and glass rays hit take
  // their shading from the keyframes that saw them (false: shaded by the tracer).
  bool keyframe_shading = true;
  // ... and those their pixels do not show from what the keyframes' own mirror and glass
  // rays hit (Frame::reflections; with keyframe_shading only).
  bool keyframe_reflections = true;
  // Hybrid: each segment's middle frame is derived first, and its traced pixels shade
  // the hole points of the segment's other frames that they hold
  // (engine/warp/middle_frame_records.hpp; with keyframe_shading only).
  bool middle_shading = true;
  // Derived frames trace the pixels at edges between objects
  // (DeriveOptions::trace_edges).
  bool trace_edges = true;
  // ... and take their traced diffuse pixels' shading from the keyframes' pixels that
  // show them (DeriveOptions::traced_from_keyframes; with keyframe_shading only).
  bool traced_from_keyframes = true;
  // Image files: pattern with a frame number (io/output_pattern.hpp); empty: none.
  std::string out_pattern;
  bool float_color = false;  // EXR colour as float instead of half
  // EXR channels: All (INTERFACE.md: colour, Z, id and the pixel flow) or Color (R, G,
  // B only: no flow to compute and an eighth of the bytes to write, for frames that are
  // only looked at or scored, as the bench's).
  ExrChannels exr_channels = ExrChannels::All;
  bool png16 = false;  // 16-bit PNG
  VideoKind video =
      VideoKind::None;  // Y4m / Rgb*: on stdout; Encode: ffmpeg into video_file
  bool y4m_420 = false;
  std::string video_file;
  std::string stats_file;  // per-frame statistics as JSON lines; empty: none
  // The folder where the scene's indirect light is kept between runs
  // (io/light_cache_folder.hpp); empty: computed every run. The frames are the same.
  std::string light_cache;
  bool resume = false;    // keep the frames on disk that this run would make
  bool overwrite = true;  // without resume: false refuses a range with existing files
};

// What the run has set up, once the tracer is built and before the first frame.
struct RunSetup {
  std::string scene_name;
  std::size_t triangles = 0, objects = 0;
  int first = 0, last = 0, frame_count = 0;  // the first and last frame to write, and
                                             // the walkthrough's length
  int selected = 0;       // frames the run writes (first..last, or fewer with a step or
                          // a list)
  std::string selection;  // as the user wrote it: "0-199", "0-100x2,150"
  double load_seconds = 0, tracer_seconds = 0;
  std::size_t bvh_bytes = 0, bvh_build_peak_bytes = 0;
  int light_samples = 0;
  std::int64_t plan_bytes = 0;
  int pool_frames = 0, window_frames = 0, keyframes_held = 0;
  int keyframes_wanted = 0;  // the most the recursion may need (MemoryPlan)
  std::string viewing;       // the metric's conditions (hybrid only; empty otherwise)
  std::string light;         // what --light did to the scene, and why; empty: nothing
  std::string textures;      // the texture maps and their cache; empty: none
  std::string light_cache;   // what the light cache did (Tracer); empty: none given
  int first_missing = 0;     // with resume: the first frame to render
  int kept = 0;              // with resume: frames of the selection kept
  std::string fingerprint;   // this run's (run_fingerprint.hpp), in every frame it writes
  int existing = 0;          // frame files of the range already on disk
  // With resume, the existing frames that are rendered again: made by another run (its
  // fingerprint differs; `differences` says how, for the first of them) or carrying no
  // fingerprint (another program's, an older version's, or unreadable).
  int other_run = 0, unmarked = 0, first_other_run = -1;
  std::vector<std::string> differences;
  bool nothing_to_do = false;  // resume of a finished range: no tracer was built
};

// One frame as it leaves the run (after the filter), for a caller that keeps frames.
struct RunFrame {
  const Frame& frame;       // the frame as rendered (G-buffer, unfiltered colour)
  const Plane<V3f>& color;  // the colour written
  const FrameStats& stats;
};

struct RunHooks {
  std::function<void(const RunSetup&)> setup;
  // done: frames of the range finished (kept ones included), memory: bytes accounted.
  std::function<void(int done, int total, std::int64_t memory)> progress;
  std::function<void(const RunFrame&)> frame;  // every frame written, in order
  std::function<bool()> stop;                  // true: stop after the frame in progress
};

struct RunSummary {
  int first = 0, last = 0;  // the first and last frame of the selection
  int written = 0;          // frames written by this run
  int rendered = 0;         // frames rendered, the neighbours outside the selection
                            // included
  int stretches = 0;        // runs of consecutive frames the stream rendered
  int keyframes = 0, reused = 0, analyses = 0, splits = 0, specular_skipped = 0,
      at_rest = 0;
  int keyframes_traced_again = 0;  // gave up their place inside --memory (FrameSource)
  double trace_seconds = 0, warp_seconds = 0, filter_seconds = 0, aqm_seconds = 0,
         output_seconds = 0;           // summed over the frames written
  std::uint64_t primary_rays = 0;      // of the frames written
  std::uint64_t all_primary_rays = 0;  // of every frame rendered
  std::size_t traced_pixels = 0;
  // Diffuse hits of the derived frames' re-traced mirror and glass rays, and those whose
  // shading came from the keyframes (of those, from their reflections).
  std::uint64_t secondary_hits = 0, secondary_hits_from_keyframes = 0,
                secondary_hits_from_reflections = 0, secondary_hits_from_middle = 0;
  // The derived frames' traced pixels shaded from their keyframes' pixels and from their
  // segments' middle frames, and the pixels traced to derive those middle frames first
  // (in traced_pixels too).
  std::size_t from_keyframes = 0, from_middle = 0, middle_traced = 0;
  double source_busy = 0, keyframe_busy = 0, filter_busy = 0, output_busy = 0,
         source_waited = 0, wall = 0;
  std::int64_t peak_accounted = 0, budget = 0;
  bool stopped = false;
};

// The set-up's stages as they begin and end (loading the scene and the path; the BVH
// and the lighting), for a caller that reports them while they run.
struct SetupHooks {
  std::function<void(const std::string& stage)> begins;
  std::function<void(const std::string& stage, double seconds)> ends;
};

// A run in two steps: the constructor does the set-up (scene, path, memory plan, tracer),
// run() renders. Callers that need the tracer or the walkthrough between the two (to
// compare the frames with traces of the same cameras) take them from here.
class RenderRun {
 public:
  // Throws wt::Error (UsageError for options wrong by themselves) naming the option, file
  // or line; a budget below the plan is refused before the BVH is built.
  explicit RenderRun(const RunOptions& options, const SetupHooks& stages = {});
  ~RenderRun();
  RenderRun(const RenderRun&) = delete;
  RenderRun& operator=(const RenderRun&) = delete;

  const RunSetup& setup() const;
  // Throws wt::Error when the range was complete (setup().nothing_to_do): none was built.
  const Walkthrough& walkthrough() const;
  const Tracer& tracer() const;
  // Renders the range once (hooks.setup is not called: setup() has it).
  RunSummary run(const RunHooks& hooks = {});

 private:
  void scan_existing_frames(int first, int last);
  void fill_setup(int first, int last, double load_seconds);
  struct State;
  std::unique_ptr<State> state_;
};

// Set-up, hooks.setup, then the run.
RunSummary render_walkthrough(const RunOptions& options, const RunHooks& hooks = {});

// The tracer's rays as the coverage antialiasing asks for them (the run's sampler; the
// benches use the same).
CoverageSampler coverage_sampler(const Tracer& tracer);

}  // namespace wt
