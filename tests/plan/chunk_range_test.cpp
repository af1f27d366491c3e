#include "engine/plan/chunk_range.hpp"
#include "engine/util/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace wt {
namespace {

std::vector<ChunkRange> all_chunks(const KeySpacing& s, int n) {
  std::vector<ChunkRange> r;
  for (int i = 1; i <= n; ++i) r.push_back(chunk_range(s, {i, n}));
  return r;
}

TEST(ChunkRange, ThreeChunksOfTheDefaultAtrium) {
  // 200 frames, keyframes 0, 25, ..., 175, 199: 8 segments, split 2 + 3 + 3.
  const std::vector<ChunkRange> c = all_chunks(KeySpacing(200, 25), 3);
  EXPECT_EQ(c[0].first, 0);
  EXPECT_EQ(c[0].last, 49);
  EXPECT_EQ(c[1].first, 50);
  EXPECT_EQ(c[1].last, 124);
  EXPECT_EQ(c[2].first, 125);
  EXPECT_EQ(c[2].last, 199);
}

TEST(ChunkRange, OneChunkIsTheWholeWalkthroughAndOneFrameHasOneSegment) {
  const ChunkRange whole = chunk_range(KeySpacing(60, 10), {1, 1});
  EXPECT_EQ(whole.first, 0);
  EXPECT_EQ(whole.last, 59);
  const ChunkRange single = chunk_range(KeySpacing(1, 25), {1, 1});
  EXPECT_EQ(single.first, 0);
  EXPECT_EQ(single.last, 0);
  EXPECT_EQ(segment_count(KeySpacing(1, 25)), 1);
  EXPECT_EQ(segment_count(KeySpacing(2, 25)), 1);
  EXPECT_EQ(segment_count(KeySpacing(60, 10)), 6);
  EXPECT_EQ(segment_count(KeySpacing(61, 10)), 6);
  EXPECT_EQ(segment_count(KeySpacing(62, 10)), 7);
}

// Every frame exactly once, in order; every chunk starts on a keyframe and is whole
// initial segments; the chunks differ by at most one segment (K + 1 frames: the last
// segment also holds the last frame).
TEST(ChunkRange, CoversEveryFrameOnceAlignedToSegmentsAndEven) {
  for (int frames = 1; frames <= 130; ++frames)
    for (int k = 1; k <= 27; ++k) {
      const KeySpacing s(frames, k);
      const int segments = segment_count(s);
      for (int n = 1; n <= segments; ++n) {
        const std::vector<ChunkRange> c = all_chunks(s, n);
        int next = 0, smallest = frames, largest = 0;
        for (const ChunkRange& r : c) {
          ASSERT_EQ(r.first, next) << frames << " frames, K " << k << ", N " << n;
          ASSERT_LE(r.first, r.last);
          ASSERT_TRUE(s.is_keyframe(r.first));
          // Whole segments: the chunk's frames after its first keyframe lie in segments
          // that start inside it.
          ASSERT_GE(s.segment_of(r.last).a, r.first);
          if (r.last != frames - 1) {
            ASSERT_TRUE(s.is_keyframe(r.last + 1));
          }
          smallest = std::min(smallest, r.last - r.first + 1);
          largest = std::max(largest, r.last - r.first + 1);
          next = r.last + 1;
        }
        ASSERT_EQ(next, frames);
        ASSERT_LE(largest - smallest, k + 1)
            << frames << " frames, K " << k << ", N " << n;
      }
    }
}

TEST(ChunkRange, AsManyChunksAsSegmentsGivesOneSegmentEach) {
  const KeySpacing s(60, 10);
  const std::vector<ChunkRange> c = all_chunks(s, 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(c[static_cast<std::size_t>(i)].first, 10 * i);
    EXPECT_EQ(c[static_cast<std::size_t>(i)].last, i == 5 ? 59 : 10 * i + 9);
  }
}

void expect_refused(const KeySpacing& s, ChunkIndex c, const std::string& words) {
  try {
    chunk_range(s, c);
    ADD_FAILURE() << c.index << "/" << c.count << " was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(ChunkRange, RefusesIndicesOutOfRangeAndMoreChunksThanSegments) {
  const KeySpacing s(60, 10);
  expect_refused(s, {0, 3}, "between 1 and N");
  expect_refused(s, {4, 3}, "between 1 and N");
  expect_refused(s, {-1, 3}, "between 1 and N");
  expect_refused(s, {1, 0}, "at least 1");
  expect_refused(s, {1, 7}, "6 segments");
  expect_refused(s, {7, 7}, "at most 6 chunks");
  expect_refused(KeySpacing(1, 25), {1, 2}, "1 segments");
}

TEST(ChunkRange, ParsesIOfN) {
  EXPECT_EQ(parse_chunk("2/3").index, 2);
  EXPECT_EQ(parse_chunk("2/3").count, 3);
  EXPECT_EQ(parse_chunk(" 10 / 12 ").index, 10);
  EXPECT_EQ(parse_chunk("1/1").count, 1);
  for (const char* bad : {"", "3", "0/3", "4/3", "1/0", "-1/3", "1/-3", "a/b", "1/3/5",
                          "1.5/3", "1234567890/3"})
    EXPECT_THROW(parse_chunk(bad), Error) << "'" << bad << "'";
  try {
    parse_chunk("0/3");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--chunk '0/3'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wt
