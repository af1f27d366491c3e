#pragma once
// The keyframe trace stage: a thread that ray traces the keyframes the source asks for,
// so that the trace of the next keyframe overlaps the warps, the metric and the filter of
// the current segment. Requests and results travel on stage queues; the source keeps the
// traced keyframes it still needs and drops them as its segments pass. Each held keyframe
// is accounted in the run's MemoryAccount.
#include "budgets/frame_pool.hpp"
#include "engine/scene/camera_path.hpp"
#include "engine/stream/stage_queue.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/keyframe_reflections.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <set>
#include <thread>

namespace wt {

struct TracedKeyframe {
  Frame frame;
  AccountedBytes bytes;
  double trace_seconds = 0;
  std::uint64_t primary_rays = 0;
};

// The most diffuse hits of its mirror and glass rays a width x height keyframe keeps
// (Frame::reflections): one for every fourth pixel.
inline std::size_t keyframe_reflections_cap(int width, int height) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) / 4;
}

// What tracing a width x height keyframe with reflections holds besides the keyframe: a
// band of tiles' hits, then the sort of its records.
inline std::size_t keyframe_trace_bytes(int width, int height) {
  return std::max(
      Tracer::secondary_hits_trace_bytes(width),
      KeyframeReflections::build_bytes(keyframe_reflections_cap(width, height)));
}

// The bytes a held width x height keyframe takes: its planes, its warp shading and, in
// a scene with mirrors or glass, its reflections.
inline std::size_t keyframe_bytes(int width, int height, bool reflections) {
  return frame_bytes(width, height) +
         static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
             sizeof(V3f) +
         (reflections
              ? KeyframeReflections::bytes_for(keyframe_reflections_cap(width, height))
              : 0);
}

class KeyframeStage {
 public:
  // width x height frames of `walk` traced by `tracer`; account may be null.
  KeyframeStage(const Walkthrough& walk, const Tracer& tracer, int width, int height,
                MemoryAccount* account);
  ~KeyframeStage();
  KeyframeStage(const KeyframeStage&) = delete;
  KeyframeStage& operator=(const KeyframeStage&) = delete;

  // Whether keyframes keep the diffuse hits of their mirror and glass rays
  // (Frame::reflections; the default where the scene has mirrors or glass). Before the
  // first request.
  void set_reflections(bool on) { reflections_ = on; }
  // The most keyframes held and in trace at once (0: no bound; else at least 2: the two
  // ends of a segment). Before the first request.
  void set_capacity(int keyframes);
  // Asks for keyframe f ahead of its use (once; a request of a held or requested frame,
  // or one that finds every place taken, does nothing: get() traces it then).
  void request(int frame);
  // Keyframe f, waiting for its trace (requesting it first when needed). Where every
  // place is taken, a held keyframe gives up its place first: the one furthest ahead
  // (a pending segment's end, traced again when it comes), else the oldest one other
  // than the last got (the other end of the caller's segment, which a source gets just
  // before: the keyframes behind both are done with). Rethrows what the trace threw.
  const TracedKeyframe& get(int frame);
  // Frees the held keyframes before `frame`.
  void drop_before(int frame);
  double busy_seconds() const { return static_cast<double>(busy_ns_.load()) * 1e-9; }
  // Keyframes traced (or in trace), and of those the ones traced again after giving up
  // their place.
  int traced() const { return traced_; }
  int traced_again() const { return traced_again_; }

 private:
  struct Result {
    int frame = -1;
    std::unique_ptr<TracedKeyframe> key;
    std::exception_ptr error;
  };
  void run();
  void push(int frame);  // to the trace, counting a re-trace
  bool full() const;     // every place held or in trace
  // Moves the next finished trace into held_ (waiting for it); rethrows its error.
  int receive();
  // Frees a place for frame f's trace; false where none can be freed now.
  bool evict_for(int frame);

  const Walkthrough& walk_;
  const Tracer& tracer_;
  int width_, height_;
  MemoryAccount* account_;
  StageQueue<int> requests_;
  StageQueue<Result> results_;
  std::set<int> requested_;
  std::map<int, std::unique_ptr<TracedKeyframe>> held_;
  std::set<int> evicted_;  // gave up their place (a later trace of them is a re-trace)
  int capacity_ = 0;
  int last_got_ = -1;
  int traced_ = 0;
  int traced_again_ = 0;
  std::atomic<bool> quit_{false};
  std::atomic<bool> reflections_{true};
  std::atomic<long long> busy_ns_{0};
  std::thread thread_;
};

}  // namespace wt
