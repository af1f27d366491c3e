#include "engine/stream/frame_stream.hpp"

#include "engine/stream/stage_queue.hpp"
#include "engine/util/error.hpp"

#include <atomic>
#include "engine/util/timing.hpp"

#include <chrono>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

namespace wt {

namespace {
using clock_type = Clock;

// The first failure of any stage; the others see failed() and stop.
class Failure {
 public:
  void record(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::move(e);
    failed_ = true;
  }
  bool failed() const { return failed_.load(); }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
  std::atomic<bool> failed_{false};
};
}  // namespace

std::size_t output_buffer_bytes(int width, int height, bool filter, bool flow) {
  const std::size_t n =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return (filter ? n * sizeof(V3f) : 0) +
         (flow ? 2 * n * (sizeof(V2f) + sizeof(std::uint8_t)) : 0);
}

FrameStream::FrameStream(const StreamConfig& config, int width, int height,
                         MemoryAccount& account)
    : config_(config), width_(width), height_(height), account_(account) {
  if (config_.pool_frames < 2 * config_.halo + 2)
    throw Error("stream: a pool of " + std::to_string(config_.pool_frames) +
                " frames cannot hold the window");
  if (config_.output_jobs < 1) throw Error("stream: no output buffer");
}

StreamReport FrameStream::run(const Render& render, const Write& write) {
  const auto start = clock_type::now();
  FramePool frames(config_.pool_frames,
                   static_cast<std::int64_t>(frame_bytes(width_, height_)), account_);
  OutputPool outputs(
      config_.output_jobs,
      static_cast<std::int64_t>(output_buffer_bytes(
          width_, height_, static_cast<bool>(config_.filter), config_.flow)),
      account_);
  if (!frames.reserved() || !outputs.reserved())
    throw Error("memory budget: the frame pool (" + std::to_string(config_.pool_frames) +
                " frames) does not fit");
  const AccountedBytes filter_bytes(&account_, config_.filter ? config_.filter_bytes : 0,
                                    "the filter workspace");
  StageQueue<FramePool::Handle>
      rendered;                // source -> filter; an empty handle ends the stream
  StageQueue<OutputJob> jobs;  // filter -> output
  Failure failure;
  // A stop starts no new frame; the frames already rendered are still filtered and
  // written where their neighbours are there (a frame without them would differ from
  // the uninterrupted run's). A failure ends every stage at once.
  const auto stopping = [&] { return config_.stop && config_.stop(); };
  const auto give_up = [&] { return failure.failed() || stopping(); };
  const auto failed = [&] { return failure.failed(); };
  StreamReport report;
  std::atomic<long long> source_ns{0}, filter_ns{0};

  std::thread source([&] {
    try {
      for (int i = config_.render_first; i <= config_.render_last && !give_up(); ++i) {
        FramePool::Handle slot = frames.acquire(give_up);
        if (!slot) break;
        const auto t0 = clock_type::now();
        render(i, *slot);
        source_ns +=
            std::chrono::duration_cast<std::chrono::nanoseconds>(clock_type::now() - t0)
                .count();
        rendered.push(std::move(slot));
      }
    } catch (...) {
      failure.record(std::current_exception());
    }
    rendered.push(FramePool::Handle());
  });

  std::thread filter([&] {
    try {
      std::deque<FramePool::Handle> window;  // consecutive frames
      int next = config_.emit_first;
      const auto find = [&](int index) -> const Frame* {
        for (const FramePool::Handle& h : window)
          if (h->frame.index == index) return &h->frame;
        return nullptr;
      };
      const auto emit = [&](int c) {
        OutputJob job;
        job.index = c;
        if (config_.skip && config_.skip(c)) {
          job.skip = true;
          jobs.push(std::move(job));
          return true;
        }
        for (const FramePool::Handle& h : window)
          if (h->frame.index == c) job.frame = h;
        job.buffer = outputs.acquire(failed);
        if (!job.buffer) return false;
        const auto t0 = clock_type::now();
        const Frame& f = job.frame->frame;
        if (config_.flow) {
          const Frame* before = find(c - 1);
          const Frame* after = find(c + 1);
          job.buffer->flow = frame_flow(
              f.camera, f.depth, before ? &before->camera : nullptr,
              before ? &before->depth : nullptr, after ? &after->camera : nullptr,
              after ? &after->depth : nullptr);
          job.has_flow = true;
          job.flow_seconds = seconds_since(t0);
        }
        if (config_.filter) {
          const auto tf = clock_type::now();
          std::vector<const Frame*> taps;
          for (int k = -config_.halo; k <= config_.halo; ++k) taps.push_back(find(c + k));
          const StreamConfig::FilterReport fr =
              config_.filter(taps, config_.halo, job.buffer->filtered);
          job.aa_pixels = fr.pixels;
          job.aa_shaded = fr.shaded;
          job.aa_rays = fr.rays;
          job.filtered = true;
          job.filter_seconds = seconds_since(tf);
        }
        filter_ns +=
            std::chrono::duration_cast<std::chrono::nanoseconds>(clock_type::now() - t0)
                .count();
        jobs.push(std::move(job));
        return true;
      };
      // Frame c is due once the frames up to c + halo (those the run renders) are here.
      const auto emit_due = [&](bool all_rendered) {
        while (next <= config_.emit_last && !window.empty() &&
               (all_rendered || window.back()->frame.index >=
                                    std::min(next + config_.halo, config_.render_last))) {
          if (!find(next))
            throw Error("stream: frame " + std::to_string(next) +
                        " missing from the window");
          if (!emit(next)) return;
          ++next;
          while (!window.empty() && window.front()->frame.index < next - config_.halo)
            window.pop_front();
        }
      };
      for (;;) {
        std::optional<FramePool::Handle> h = rendered.pop(failed);
        if (!h) break;
        if (!*h) {
          if (!give_up()) emit_due(true);  // after a stop, the neighbours may be missing
          break;
        }
        window.push_back(std::move(*h));
        emit_due(false);
      }
    } catch (...) {
      failure.record(std::current_exception());
    }
    OutputJob end;
    end.end = true;
    jobs.push(std::move(end));
  });

  // The output stage runs on the calling thread.
  try {
    for (;;) {
      std::optional<OutputJob> job = jobs.pop([&] { return failure.failed(); });
      if (!job || job->end) break;
      if (job->skip) {
        ++report.skipped;
        continue;
      }
      const auto t0 = clock_type::now();
      write(*job);
      report.output_busy += seconds_since(t0);
      ++report.written;
    }
  } catch (...) {
    failure.record(std::current_exception());
  }
  source.join();
  filter.join();
  failure.rethrow();
  report.stopped = stopping();
  report.source_busy = static_cast<double>(source_ns.load()) * 1e-9;
  report.filter_busy = static_cast<double>(filter_ns.load()) * 1e-9;
  report.source_waited = frames.waited_seconds();
  report.wall = seconds_since(start);
  return report;
}

}  // namespace wt
