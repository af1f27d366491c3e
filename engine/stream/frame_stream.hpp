#pragma once
// The single-pass streaming scheduler (ARCHITECTURE.md): three stages on their own
// threads, linked by stage queues that carry handles into fixed pools.
//
//   source (trace / derive, in frame order) --frames--> filter (the sliding window: pixel
//   flow and motion-compensated antialiasing) --jobs--> output (files, video, stats)
//
// The source waits for a free frame slot and the filter for a free output buffer: that
// wait is the backpressure, so a walkthrough of any length holds pool_frames frames and
// output_jobs buffers, no more. Frames leave in order (one producer per queue). A frame
// is emitted once the halo frames after it exist (or the walkthrough ends). On a stop the
// stages finish the item in hand and return; on a failure in any stage the others stop
// and run() rethrows it.
#include "budgets/frame_pool.hpp"
#include "engine/frame/frame.hpp"
#include "engine/stream/frame_source.hpp"
#include "engine/warp/pixel_flow.hpp"

#include <cstdint>
#include <functional>
#include <span>

namespace wt {

struct StreamFrame {
  Frame frame;
  FrameStats stats;
};
using FramePool = SlotPool<StreamFrame>;

// What the filter stage hands the writer: the frame (its G-buffer as rendered), the
// colour to write (filtered, or the frame's own), the flow to its neighbours.
struct OutputBuffer {
  Plane<V3f> filtered;
  FrameFlow flow;
};
using OutputPool = SlotPool<OutputBuffer>;

struct OutputJob {
  int index = -1;
  bool end = false;   // the stream's end (no frame)
  bool skip = false;  // a frame not written (complete already); no frame
  FramePool::Handle frame;
  OutputPool::Handle buffer;
  bool filtered = false;  // buffer->filtered holds the colour, else frame->frame.color
  bool has_flow = false;
  double filter_seconds = 0, flow_seconds = 0;
  // What the antialiasing did (coverage: the pixels it resolved from sub-samples, the
  // sub-samples it shaded, its primary rays).
  std::size_t aa_pixels = 0, aa_shaded = 0, aa_rays = 0;
  const Plane<V3f>& color() const {
    return filtered ? buffer->filtered : frame->frame.color;
  }
};

struct StreamConfig {
  int render_first = 0, render_last = -1;  // frames rendered (the range and its halo)
  int emit_first = 0, emit_last = -1;      // frames written
  int halo = 0;                            // frames needed on each side of a written one
  // The antialiasing of the window's centre frame into `out` (none: the frame's colour is
  // written). It may return what it did; `filter_bytes` is its workspace.
  struct FilterReport {
    std::size_t pixels = 0, shaded = 0, rays = 0;
  };
  using Filter = std::function<FilterReport(std::span<const Frame* const> window,
                                            int centre, Plane<V3f>& out)>;
  Filter filter;
  std::int64_t filter_bytes = 0;
  bool flow = false;    // compute the pixel flow for the writer
  int pool_frames = 3;  // from the memory plan (budgets/)
  int output_jobs = 2;
  std::function<bool(int)> skip;  // frames not to write (complete already); may be empty
  std::function<bool()> stop;     // a signal asked to stop; may be empty
};

struct StreamReport {
  int written = 0, skipped = 0;
  bool stopped = false;
  // Seconds each stage spent working (not waiting), and the source's wait for a slot.
  double source_busy = 0, keyframe_busy = 0, filter_busy = 0, output_busy = 0,
         source_waited = 0;
  double wall = 0;
};

// The bytes of one output buffer at width x height.
std::size_t output_buffer_bytes(int width, int height, bool filter, bool flow);

class FrameStream {
 public:
  using Render = std::function<void(int frame, StreamFrame& slot)>;
  using Write = std::function<void(const OutputJob& job)>;
  // The pools' bytes are reserved in `account` (which may refuse: wt::Error).
  FrameStream(const StreamConfig& config, int width, int height, MemoryAccount& account);
  StreamReport run(const Render& render, const Write& write);

 private:
  StreamConfig config_;
  int width_, height_;
  MemoryAccount& account_;
};

}  // namespace wt
