// The contact sheet's thumbnails are area averages (the truth: the mean of the pixels a
// thumbnail pixel covers, worked out by hand), and its layout marks exactly the
// keyframes.
#include <gtest/gtest.h>

#include <cmath>

#include "tools/walkthrough/contact_sheet.hpp"
#include "tools/walkthrough/pixel_font.hpp"

namespace wt {
namespace {

double mean_of(const Plane<V3f>& p) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p[i].x;
  return s / static_cast<double>(p.size());
}

TEST(Thumbnail, IsTheAreaMeanOfWhatEachPixelCovers) {
  // A 1-pixel checkerboard halved: every thumbnail pixel covers two black and two white.
  Plane<V3f> checker(8, 6);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) checker(x, y) = V3f(static_cast<float>((x + y) % 2));
  const Plane<V3f> half = thumbnail(checker, 4);
  ASSERT_EQ(half.width(), 4);
  ASSERT_EQ(half.height(), 3);
  for (std::size_t i = 0; i < half.size(); ++i) EXPECT_NEAR(half[i].x, 0.5f, 1e-6f);
  // 5 columns into 2: each output pixel covers 2.5 source columns; columns 0-4 hold
  // 0, 1, 2, 3, 4: (0 + 1 + 0.5 * 2) / 2.5 = 0.8 and (0.5 * 2 + 3 + 4) / 2.5 = 3.2.
  Plane<V3f> ramp(5, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) ramp(x, y) = V3f(static_cast<float>(x));
  const Plane<V3f> two = thumbnail(ramp, 2);
  ASSERT_EQ(two.width(), 2);
  ASSERT_EQ(two.height(), 2);
  EXPECT_NEAR(two(0, 0).x, 0.8f, 1e-5f);
  EXPECT_NEAR(two(1, 1).x, 3.2f, 1e-5f);
  // Odd sizes keep the mean (the weights of every output pixel sum to one).
  Plane<V3f> odd(97, 61);
  for (int y = 0; y < 61; ++y)
    for (int x = 0; x < 97; ++x)
      odd(x, y) = V3f(static_cast<float>((x * 7 + y * 3) % 11));
  EXPECT_NEAR(mean_of(thumbnail(odd, 31)), mean_of(odd), 0.05);
  // Never wider than the frame, never empty.
  EXPECT_EQ(thumbnail(odd, 500).width(), 97);
  EXPECT_EQ(thumbnail(Plane<V3f>(400, 1), 10).height(), 1);
}

int count_colour(const Plane<V3f>& p, V3f c, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < p.height(); ++y)
    for (int x = x0; x < x1; ++x)
      if ((p(x, y) - c).length() < 1e-6f) ++n;
  return n;
}

TEST(ContactSheet, MarksTheKeyframesAndOnlyThem) {
  SheetThumbnail key{Plane<V3f>(40, 30, V3f(0.5f)), "0 KEY", true};
  SheetThumbnail derived{Plane<V3f>(40, 30, V3f(0.5f)), "1 DERIVED 5%", false};
  SheetLayout layout;
  layout.columns = 2;
  const Plane<V3f> sheet = contact_sheet({"SCENE"}, {key, derived}, layout);
  const int half = sheet.width() / 2;
  // The key's border runs round its 40 x 30 thumbnail, 2 pixels wide.
  const int border = (40 + 4) * (30 + 4) - 40 * 30;
  EXPECT_GE(count_colour(sheet, sheet_key_colour(), 0, half), border);
  EXPECT_EQ(count_colour(sheet, sheet_key_colour(), half, sheet.width()), 0);
  // Both thumbnails are there whole.
  EXPECT_EQ(count_colour(sheet, V3f(0.5f), 0, half), 40 * 30);
  EXPECT_EQ(count_colour(sheet, V3f(0.5f), half, sheet.width()), 40 * 30);
  // More thumbnails than columns wrap into rows of the same width.
  const Plane<V3f> rows = contact_sheet({}, {key, derived, derived}, layout);
  EXPECT_EQ(rows.width(), sheet.width());
  EXPECT_GT(rows.height(), sheet.height());
}

TEST(PixelFont, DrawsInsideTheImageOnlyAndMeasuresWhatItDraws) {
  Plane<V3f> image(12, 5, V3f(0.0f));
  draw_text(image, "10", -2, 0, 1);  // partly off the left edge: no crash, clipped
  draw_text(image, "ZZZZZZ", 8, 3, 2);
  EXPECT_EQ(text_width("10", 1), 3 + 1 + 3);
  EXPECT_EQ(text_width("1.5", 2), 2 * (3 + 1 + 1 + 1 + 3));
  EXPECT_EQ(text_width("", 3), 0);
  // Lower case is drawn as upper case; unknown characters as a space.
  Plane<V3f> a(3, 5, V3f(0.0f)), b(3, 5, V3f(0.0f)), c(3, 5, V3f(0.0f));
  draw_text(a, "k", 0, 0, 1);
  draw_text(b, "K", 0, 0, 1);
  draw_text(c, "~", 0, 0, 1);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  EXPECT_EQ(mean_of(c), 0.0);
}

}  // namespace
}  // namespace wt
