#pragma once
// The plan of a run's memory, made before the first frame: what the run will hold at its
// peak, item by item, and the frame pool and window that follow from it. This is the one
// place that decides how many frames a run may hold; the stages only take what it gives.
#include <cstdint>
#include <string>
#include <vector>

namespace wt {

// What the run is, as far as memory goes. Every per-frame figure comes from the stage
// that owns the buffers (their *_bytes functions), so the plan follows the code.
struct RunShape {
  std::int64_t frame_bytes = 0;     // one frame's planes (colour and G-buffer)
  std::int64_t keyframe_bytes = 0;  // one held keyframe (0: frame_bytes)
  // The keyframe being traced, besides its planes: the diffuse hits of its mirror and
  // glass rays before they are kept (keyframe_trace_bytes).
  std::int64_t keyframe_trace_bytes = 0;
  int halo = 0;            // frames on each side the filter (or the flow) needs
  bool keyframes = false;  // fixed or hybrid: keyframes held by the source
  int key_every = 25;      // initial segment length (the recursion's depth follows)
  bool recursion = false;  // hybrid: keyframes pending in the segment recursion
  std::int64_t derive_bytes = 0;  // working set of deriving one frame (two warps, blend)
  // hybrid: the metric and the analysis of a middle frame, besides deriving's working
  // set: it borrows the two warps and frees their scratch while it compares (the source
  // does one, then the other)
  std::int64_t analysis_bytes = 0;
  // Of those, what the metric's second thread holds (its scratch; the minimum runs the
  // metric on one thread).
  std::int64_t metric_thread_bytes = 0;
  std::int64_t filter_bytes = 0;    // the filter's workspace
  std::int64_t output_bytes = 0;    // one output job: filtered colour, flow planes
  std::int64_t writer_bytes = 0;    // the writers' buffers, one set for the run
  std::int64_t scene_bytes = 0;     // meshes and materials as loaded
  std::int64_t bvh_bytes = 0;       // Embree's BVH at its build peak (an upper bound)
  std::int64_t lighting_bytes = 0;  // the tracer's light samples and indirect light store
  // The lighting's set-up peak (the kept store included): its work buffers are freed
  // before the first frame's buffers exist, so they share those bytes.
  std::int64_t lighting_setup_bytes = 0;
  // The texture maps' tile cache at its cap, the texture system's own tables and its
  // libraries (kTextureLibraryBytes) (0: the scene has no texture maps).
  std::int64_t texture_bytes = 0;
};

// When an item is held: for the whole run, only while the scene is set up (before any
// frame), or only once frames are rendered. The run's peak is what is always held plus
// the larger of the other two.
enum class MemoryPhase { Always, SetUp, Frames };

struct MemoryItem {
  std::string what;
  std::int64_t bytes = 0;
  MemoryPhase phase = MemoryPhase::Always;
};

struct MemoryPlan {
  int window_frames = 0;  // frames the filter stage holds at once
  int pool_frames =
      0;  // the frame pool: the window, one being rendered, one being written
  int output_jobs = 0;  // output buffers in flight between the filter and the writer
  // Keyframes the source may hold at once, and the most its recursion may need (the
  // pending ones and one traced ahead): fewer where the budget holds fewer, never below
  // kMinKeyframesHeld (the pending ones furthest ahead are then traced again, and at
  // two none is traced ahead).
  int keyframes_held = 0;
  int keyframes_wanted = 0;
  int metric_threads = 2;  // the segment analysis's metric (1 at the minimum)
  std::vector<MemoryItem> items;
  std::int64_t total() const;
  std::int64_t phase_bytes(MemoryPhase phase) const;
  // Accounted at run time (everything but the program baseline).
  std::int64_t accounted() const;
  std::string describe() const;  // one line per item
};

// What the program itself, its libraries, thread stacks and the allocator's slack take
// before any of the run's buffers: a fixed allowance, so that the minimum is
// reproducible.
inline constexpr std::int64_t kProgramBaselineBytes = std::int64_t{48} << 20;
// Embree's BVH build peak per triangle, an upper bound (measured: 153 B on the atrium,
// 74k triangles, high build quality) plus a fixed part per geometry.
inline constexpr std::int64_t kBvhBytesPerTriangle = 256;
// What loading the texture module (OpenImageIO and its ~250 libraries) adds to the
// process's resident memory, for scenes with texture maps: measured 116 MiB (a textured
// room against the same room without its maps, 320x240, peak RSS 177 against 61 MiB).
inline constexpr std::int64_t kTextureLibraryBytes = std::int64_t{128} << 20;
inline constexpr std::int64_t kBvhBytesPerObject = 16 << 10;

// Keyframes the hybrid's depth-first recursion holds at once for an initial segment of
// `key_every` frames: the current segment's two ends and the right end of every pending
// sibling, log2 of the segment length deep.
int keyframes_pending(int key_every);

// A segment's two ends and the next one traced ahead (while the source derives).
inline constexpr int kKeyframesTracingAhead = 3;
// A segment's two ends: the next keyframe's trace waits for a place, and the source for
// the trace.
inline constexpr int kMinKeyframesHeld = 2;

// The plan of a run of `shape` holding every keyframe its recursion may need, a frame
// pool of the window and two frames (one rendered, one written) and two output jobs;
// where budget_bytes (> 0) is below that, as many keyframes as fit, down to
// kKeyframesTracingAhead; then the stages' slack goes (one frame besides the window,
// one output job, the metric on one thread); below that the minimum (which
// require_budget refuses if it is still above the budget).
MemoryPlan plan_memory(const RunShape& shape, std::int64_t budget_bytes = 0);
// The least a run of `shape` can hold: kMinKeyframesHeld keyframes, one frame besides
// the window, one output job and the metric on one thread (the stages take turns more
// often, the metric is slower and no keyframe is traced ahead; the frames are the
// same).
MemoryPlan minimum_memory(const RunShape& shape);

// The cap of the texture maps' tile cache for a run of `budget_bytes`: a sixteenth of it,
// 8 to 256 MiB. The frames do not depend on it (a smaller cache re-reads tiles).
std::int64_t texture_cache_bytes(std::int64_t budget_bytes);

// Throws wt::Error naming --memory and the minimum when the budget is below the plan.
void require_budget(const MemoryPlan& plan, std::int64_t budget_bytes);

}  // namespace wt
