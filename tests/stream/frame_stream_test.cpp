// The streaming scheduler under stress: random delays in the source and the writer, a
// pool that is the only bound on memory, frames leaving in order, exactly once; stops
// and failures in any stage end the run without a hang.
#include "engine/stream/frame_stream.hpp"
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>

namespace wt {
namespace {

constexpr int kW = 6, kH = 4;

Camera camera_of(int frame) {
  return Camera::look_at({0.01 * frame, 0, 0}, {0.01 * frame, 0, 1}, {0, 1, 0}, 60.0, kW,
                         kH);
}

// A frame whose colour is its index (so the writer can check what it got).
void render_stamp(int i, StreamFrame& slot) {
  slot.frame = Frame(i, camera_of(i));
  slot.frame.color.fill(V3f(static_cast<float>(i), 0, 0));
  slot.frame.depth.fill(2.0f);
  slot.frame.id.fill(1u);
}

void sleep_random(std::mt19937& rng, int max_us) {
  std::this_thread::sleep_for(
      std::chrono::microseconds(std::uniform_int_distribution<int>(0, max_us)(rng)));
}

StreamConfig config_for(int first, int last, int halo) {
  StreamConfig c;
  c.render_first = std::max(0, first - halo);
  c.render_last = last + halo;
  c.emit_first = first;
  c.emit_last = last;
  c.halo = halo;
  c.pool_frames = 2 * halo + 3;
  c.output_jobs = 2;
  return c;
}

// Halo 4 (the paper's filter) and 0 (a frame needs no neighbour: PNG output with the
// coverage antialiasing); seeds 4 and 6 with the least pool and output jobs a memory plan
// gives (one frame besides the window, one job).
TEST(FrameStream, RandomDelaysLoseDuplicateOrReorderNothing) {
  for (int seed = 1; seed <= 6; ++seed) {
    const int halo = seed <= 4 ? 4 : 0;
    MemoryAccount account;
    StreamConfig c = config_for(3, 120, halo);
    c.render_last = 120 + halo;
    if (seed % 2 == 0 && seed >= 4) {
      c.pool_frames = 2 * halo + 2;
      c.output_jobs = 1;
    }
    std::mt19937 source_rng(seed), writer_rng(100 + seed);
    std::vector<int> written;
    std::atomic<int> alive{0}, most_alive{0};
    FrameStream stream(c, kW, kH, account);
    const StreamReport r = stream.run(
        [&](int i, StreamFrame& slot) {
          if (i >= c.emit_first && i <= c.emit_last) {  // to be written
            const int now = ++alive;                    // rendered, not yet written
            int most = most_alive.load();
            while (now > most && !most_alive.compare_exchange_weak(most, now)) {
            }
          }
          sleep_random(source_rng, seed % 2 ? 400 : 50);
          render_stamp(i, slot);
        },
        [&](const OutputJob& job) {
          sleep_random(writer_rng, seed % 2 ? 50 : 400);
          EXPECT_EQ(job.color()[0].x, static_cast<float>(job.index));
          EXPECT_EQ(job.frame->frame.index, job.index);
          written.push_back(job.index);
          --alive;
        });
    ASSERT_EQ(written.size(), 118u) << "seed " << seed;
    for (std::size_t k = 0; k < written.size(); ++k)
      EXPECT_EQ(written[k], 3 + static_cast<int>(k));
    EXPECT_EQ(r.written, 118);
    EXPECT_FALSE(r.stopped);
    // The pools are the only memory: reserved once, never more.
    const auto pool_bytes = static_cast<std::int64_t>(
        c.pool_frames * frame_bytes(kW, kH) +
        c.output_jobs * output_buffer_bytes(kW, kH, false, false));
    EXPECT_EQ(account.peak(), pool_bytes);
    EXPECT_EQ(account.current(), 0);
    // A frame holds its slot from its rendering to its writing, so no more are in flight
    // than the pool has; and the first frame is written only once the halo after it is
    // rendered too, so at least halo + 1 of the written frames were.
    EXPECT_LE(most_alive.load(), c.pool_frames) << "seed " << seed;
    EXPECT_GE(most_alive.load(), c.halo + 1) << "seed " << seed;
  }
}

TEST(FrameStream, TheSourceWaitsForTheWriterThroughThePool) {
  MemoryAccount account;
  StreamConfig c = config_for(0, 40, 1);
  std::atomic<int> rendered{0}, written{0};
  int most_ahead = 0;
  FrameStream stream(c, kW, kH, account);
  stream.run(
      [&](int i, StreamFrame& slot) {
        render_stamp(i, slot);
        most_ahead = std::max(most_ahead, rendered.load() - written.load());
        ++rendered;
      },
      [&](const OutputJob&) {
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
        ++written;
      });
  EXPECT_EQ(written.load(), 41);
  // A slow writer: the source runs ahead by at most the pool (no unbounded queue).
  EXPECT_LE(most_ahead, c.pool_frames + c.output_jobs);
}

TEST(FrameStream, WalkthroughEndsEmitWithTheNeighboursThatExist) {
  MemoryAccount account;
  StreamConfig c = config_for(0, 9, 4);
  c.render_last = 9;  // the walkthrough has 10 frames
  std::vector<int> written;
  FrameStream(c, kW, kH, account).run(render_stamp, [&](const OutputJob& j) {
    written.push_back(j.index);
  });
  ASSERT_EQ(written.size(), 10u);
  EXPECT_EQ(written.front(), 0);
  EXPECT_EQ(written.back(), 9);
}

TEST(FrameStream, SkippedFramesAreNotWrittenButStillServeAsNeighbours) {
  MemoryAccount account;
  StreamConfig c = config_for(0, 19, 2);
  c.flow = true;
  c.skip = [](int i) { return i % 3 == 0; };
  std::vector<int> written;
  const StreamReport r =
      FrameStream(c, kW, kH, account).run(render_stamp, [&](const OutputJob& j) {
        written.push_back(j.index);
        EXPECT_TRUE(j.has_flow);
        // The neighbours exist (skipped or not), so the flow to them is valid.
        EXPECT_TRUE(j.buffer->flow.forward.valid[0] != 0);
      });
  EXPECT_EQ(r.skipped, 7);
  EXPECT_EQ(static_cast<int>(written.size()), 13);
  for (int i : written) EXPECT_NE(i % 3, 0);
}

// A stop starts no new frame, but every frame already rendered whose neighbours are
// there too is still filtered and written (an interrupted render keeps all it can).
TEST(FrameStream, AStopWritesEveryFrameWhoseNeighboursWereRendered) {
  for (int round = 0; round < 20; ++round) {
    MemoryAccount account;
    StreamConfig c = config_for(0, 1000, 4);
    std::atomic<int> written{0}, last_rendered{-1};
    std::vector<int> order;
    c.stop = [&] { return written.load() >= 5; };
    const StreamReport r = FrameStream(c, kW, kH, account)
                               .run(
                                   [&](int i, StreamFrame& slot) {
                                     render_stamp(i, slot);
                                     last_rendered = i;
                                   },
                                   [&](const OutputJob& job) {
                                     order.push_back(job.index);
                                     ++written;
                                   });
    EXPECT_TRUE(r.stopped);
    ASSERT_GE(written.load(), 5);
    for (std::size_t k = 0; k < order.size(); ++k)
      EXPECT_EQ(order[k], static_cast<int>(k));
    // Exactly the frames whose 4 neighbours after them were rendered.
    EXPECT_EQ(written.load(), last_rendered.load() - 4 + 1) << "round " << round;
    EXPECT_LT(written.load(), 1001);
    EXPECT_EQ(account.current(), 0);
  }
}

TEST(FrameStream, AFailureInAnyStageIsRethrownWithoutAHang) {
  for (int stage = 0; stage < 2; ++stage) {
    MemoryAccount account;
    StreamConfig c = config_for(0, 200, 4);
    FrameStream stream(c, kW, kH, account);
    try {
      stream.run(
          [&](int i, StreamFrame& slot) {
            if (stage == 0 && i == 17) throw Error("trace failed at 17");
            render_stamp(i, slot);
          },
          [&](const OutputJob& j) {
            if (stage == 1 && j.index == 9) throw Error("disk full at 9");
          });
      ADD_FAILURE() << "no error from stage " << stage;
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), stage == 0 ? "trace failed at 17" : "disk full at 9");
    }
    EXPECT_EQ(account.current(), 0);
  }
}

TEST(FrameStream, TheFilterStageFiltersTheRightWindow) {
  MemoryAccount account;
  StreamConfig c = config_for(0, 12, 4);
  c.render_last = 12;
  FilterOptions filter_options;
  filter_options.threads = 1;
  c.filter = [&](std::span<const Frame* const> window, int centre, Plane<V3f>& out) {
    filter_frame(window, centre, filter_options, out);
    return StreamConfig::FilterReport{};
  };
  std::vector<Frame> all;
  for (int i = 0; i <= 12; ++i) {
    StreamFrame f;
    render_stamp(i, f);
    all.push_back(f.frame);
  }
  int checked = 0;
  FrameStream(c, kW, kH, account).run(render_stamp, [&](const OutputJob& j) {
    std::vector<const Frame*> taps;
    for (int k = -4; k <= 4; ++k) {
      const int n = j.index + k;
      taps.push_back(n >= 0 && n <= 12 ? &all[static_cast<std::size_t>(n)] : nullptr);
    }
    const Plane<V3f> expected = filter_frame(taps, 4, filter_options);
    ASSERT_TRUE(j.filtered);
    for (std::size_t p = 0; p < expected.size(); ++p)
      EXPECT_EQ(j.color()[p], expected[p]) << "frame " << j.index;
    ++checked;
  });
  EXPECT_EQ(checked, 13);
}

}  // namespace
}  // namespace wt
