// --frames as render managers write it: lists, ranges and steps, each frame once and in
// order; the stretches the stream renders for them hold every frame to write with its
// neighbours and render no frame twice.
#include <gtest/gtest.h>

#include "engine/run/frame_selection.hpp"
#include "engine/util/error.hpp"

#include <algorithm>
#include <vector>

namespace wt {
namespace {

std::vector<int> frames_of(const std::string& text, int count = 1000) {
  return FrameSelection::parse(text).frames(count);
}

TEST(FrameSelection, ReadsSinglesRangesStepsAndLists) {
  EXPECT_EQ(frames_of("5"), (std::vector<int>{5}));
  EXPECT_EQ(frames_of("0-3"), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(frames_of("0-10x5"), (std::vector<int>{0, 5, 10}));
  EXPECT_EQ(frames_of("1-10:4"), (std::vector<int>{1, 5, 9}));
  EXPECT_EQ(frames_of("1,5,9-12"), (std::vector<int>{1, 5, 9, 10, 11, 12}));
  EXPECT_EQ(frames_of(" 3 - 7 x 2 , 0 "), (std::vector<int>{0, 3, 5, 7}));
  // Overlaps and repeats give each frame once, in increasing order.
  EXPECT_EQ(frames_of("4-6,0-5,5"), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(frames_of("0-100x2").size(), 51u);
  // Every frame of the walkthrough by default.
  EXPECT_EQ(FrameSelection().frames(4), (std::vector<int>{0, 1, 2, 3}));
}

TEST(FrameSelection, MalformedTextIsAUsageErrorNamingTheOption) {
  for (const char* bad : {"", " ", "a", "5-2", "0-10x0", "1,,2", "-3", "1-", "0-9x", "1,",
                          "0-9x-1", "1.5", "0-1234567890", "0x2"}) {
    try {
      FrameSelection::parse(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--frames"), std::string::npos) << e.what();
    }
  }
}

TEST(FrameSelection, AFramePastTheEndIsTheWalkthroughsFaultNotTheOptions) {
  const FrameSelection s = FrameSelection::parse("0-10,250");
  try {
    s.frames(200);
    ADD_FAILURE() << "frame 250 of 200 accepted";
  } catch (const UsageError&) {
    ADD_FAILURE() << "a range past the end is status 1 (the walkthrough), not 2";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0-199"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.frames(251).back(), 250);
}

TEST(FrameSelection, ContainsAndItsEndsAgreeWithTheListedFrames) {
  for (const char* text : {"5", "0-99", "3-100x7", "1,5,9-12", "40-50x3,7,0-2"}) {
    const FrameSelection s = FrameSelection::parse(text);
    const std::vector<int> listed = s.frames(200);
    EXPECT_EQ(s.first_frame(200), listed.front()) << text;
    EXPECT_EQ(s.last_frame(200), listed.back()) << text;  // 3-100x7 ends at 94
    for (int i = 0; i < 200; ++i)
      EXPECT_EQ(s.contains(i), std::binary_search(listed.begin(), listed.end(), i))
          << text << " frame " << i;
  }
  EXPECT_EQ(FrameSelection().last_frame(7), 6);
  EXPECT_THROW(FrameSelection::parse("3-9").last_frame(5), Error);
}

// A walkthrough of any length: the stretches come one at a time, nothing per frame is
// held, and the caller can stop them.
TEST(RenderStretches, ComeOneAtATimeOverALongWalkthroughAndStopWhenAsked) {
  const int n = 10'000'000;
  long long stretches = 0;
  RenderStretch last;
  for_each_stretch(
      0, n - 1, [](int f) { return f % 10 == 0; }, 1, n,
      [&](const RenderStretch& r) {
        ++stretches;
        last = r;
        return true;
      });
  EXPECT_EQ(stretches, n / 10);
  EXPECT_EQ(last.emit_first, n - 10);
  EXPECT_EQ(last.render_last, n - 9);
  int seen = 0;
  for_each_stretch(
      0, n - 1, [](int f) { return f % 10 == 0; }, 1, n,
      [&](const RenderStretch&) { return ++seen < 3; });
  EXPECT_EQ(seen, 3);
}

TEST(FrameSelection, TextReadsBackAsTheSameFrames) {
  for (const char* text : {"5", "0-99", "0-100x2", "1,5,9-12", "7,3-4"}) {
    const FrameSelection s = FrameSelection::parse(text);
    EXPECT_EQ(FrameSelection::parse(s.text()).frames(200), s.frames(200)) << text;
  }
  EXPECT_EQ(FrameSelection::parse("0-100x2").text(), "0-100x2");
  EXPECT_EQ(frames_text({0, 1, 2, 3, 4, 9, 11, 12}), "0-4,9,11-12");
  EXPECT_EQ(frames_text({}), "");
}

// Each frame to write is inside a stretch with `halo` frames on each side (clamped to
// the walkthrough), a stretch writes only frames between its emit bounds, and stretches
// neither overlap nor touch (they would have been one).
void expect_covering(const std::vector<int>& to_write, int halo, int count) {
  const std::vector<RenderStretch> s = render_stretches(to_write, halo, count);
  std::vector<int> rendered(static_cast<std::size_t>(count), 0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_LE(s[k].render_first, s[k].emit_first);
    EXPECT_LE(s[k].emit_last, s[k].render_last);
    if (k > 0) {
      EXPECT_GT(s[k].render_first, s[k - 1].render_last + 1);
    }
    for (int i = s[k].render_first; i <= s[k].render_last; ++i)
      ++rendered[static_cast<std::size_t>(i)];
  }
  for (const int f : to_write) {
    const auto in = std::find_if(s.begin(), s.end(), [&](const RenderStretch& r) {
      return r.emit_first <= f && f <= r.emit_last;
    });
    ASSERT_NE(in, s.end()) << "frame " << f << " is written by no stretch";
    for (int i = std::max(0, f - halo); i <= std::min(count - 1, f + halo); ++i)
      EXPECT_EQ(rendered[static_cast<std::size_t>(i)], 1)
          << "frame " << f << " neighbour " << i;
  }
}

TEST(RenderStretches, CoverEveryFrameWithItsNeighboursAndRenderNoneTwice) {
  // Every other frame with one neighbour: one stretch (the gaps are neighbours).
  const auto even = render_stretches({0, 2, 4, 6}, 1, 10);
  ASSERT_EQ(even.size(), 1u);
  EXPECT_EQ(even[0].render_first, 0);
  EXPECT_EQ(even[0].render_last, 7);
  EXPECT_EQ(even[0].emit_first, 0);
  EXPECT_EQ(even[0].emit_last, 6);
  // Every 10th: separate stretches, the frames between them not rendered.
  const auto tenth = render_stretches({0, 10, 20}, 1, 21);
  ASSERT_EQ(tenth.size(), 3u);
  EXPECT_EQ(tenth[1].render_first, 9);
  EXPECT_EQ(tenth[1].render_last, 11);
  EXPECT_EQ(tenth[2].render_last, 20);  // clamped at the walkthrough's end
  // Stretches that touch are one; a gap of one unrendered frame keeps them apart.
  EXPECT_EQ(render_stretches({2, 5}, 1, 10).size(), 1u);  // 1-3 and 4-6 touch
  EXPECT_EQ(render_stretches({2, 6}, 1, 10).size(), 2u);  // 1-3 and 5-7 leave 4 out
  expect_covering({0, 2, 4, 6}, 1, 10);
  expect_covering({0, 10, 20}, 1, 21);
  expect_covering({3, 4, 5, 17, 30, 31, 99}, 4, 100);  // the paper filter's 4
  expect_covering({0}, 4, 1);                          // a one-frame walkthrough
  EXPECT_TRUE(render_stretches({}, 1, 10).empty());
}

}  // namespace
}  // namespace wt
