#include "tools/walkthrough/pixel_font.hpp"

#include <array>
#include <cctype>
#include <cstdint>

namespace wt {
namespace {

// One row per byte, bits (width-1)..0 from left to right.
struct Glyph {
  char c;
  int width;
  std::array<std::uint8_t, kFontRows> rows;
};
constexpr Glyph kGlyphs[] = {
    {' ', 3, {0, 0, 0, 0, 0}}, {'0', 3, {7, 5, 5, 5, 7}}, {'1', 3, {2, 6, 2, 2, 7}},
    {'2', 3, {7, 1, 7, 4, 7}}, {'3', 3, {7, 1, 7, 1, 7}}, {'4', 3, {5, 5, 7, 1, 1}},
    {'5', 3, {7, 4, 7, 1, 7}}, {'6', 3, {7, 4, 7, 5, 7}}, {'7', 3, {7, 1, 2, 2, 2}},
    {'8', 3, {7, 5, 7, 5, 7}}, {'9', 3, {7, 5, 7, 1, 7}}, {'A', 3, {2, 5, 7, 5, 5}},
    {'B', 3, {6, 5, 6, 5, 6}}, {'C', 3, {3, 4, 4, 4, 3}}, {'D', 3, {6, 5, 5, 5, 6}},
    {'E', 3, {7, 4, 6, 4, 7}}, {'F', 3, {7, 4, 6, 4, 4}}, {'G', 3, {3, 4, 5, 5, 3}},
    {'H', 3, {5, 5, 7, 5, 5}}, {'I', 3, {7, 2, 2, 2, 7}}, {'J', 3, {1, 1, 1, 5, 2}},
    {'K', 3, {5, 5, 6, 5, 5}}, {'L', 3, {4, 4, 4, 4, 7}}, {'M', 3, {5, 7, 7, 5, 5}},
    {'N', 3, {6, 5, 5, 5, 5}}, {'O', 3, {2, 5, 5, 5, 2}}, {'P', 3, {6, 5, 6, 4, 4}},
    {'Q', 3, {2, 5, 5, 6, 3}}, {'R', 3, {6, 5, 6, 5, 5}}, {'S', 3, {3, 4, 2, 1, 6}},
    {'T', 3, {7, 2, 2, 2, 2}}, {'U', 3, {5, 5, 5, 5, 7}}, {'V', 3, {5, 5, 5, 5, 2}},
    {'W', 3, {5, 5, 7, 7, 5}}, {'X', 3, {5, 5, 2, 5, 5}}, {'Y', 3, {5, 5, 2, 2, 2}},
    {'Z', 3, {7, 1, 2, 4, 7}}, {'.', 1, {0, 0, 0, 0, 1}}, {'%', 3, {5, 1, 2, 4, 5}},
    {'-', 3, {0, 0, 7, 0, 0}}, {'/', 3, {1, 1, 2, 4, 4}}, {':', 1, {0, 1, 0, 1, 0}},
    {',', 1, {0, 0, 0, 1, 1}}, {';', 1, {0, 1, 0, 1, 1}}, {'(', 2, {1, 2, 2, 2, 1}},
    {')', 2, {2, 1, 1, 1, 2}}, {'+', 3, {0, 2, 7, 2, 0}}, {'=', 3, {0, 7, 0, 7, 0}},
    {'_', 3, {0, 0, 0, 0, 7}}};

const Glyph& glyph(char c) {
  const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : kGlyphs)
    if (g.c == u) return g;
  return kGlyphs[0];
}

}  // namespace

int text_width(std::string_view text, int scale) {
  int w = 0;
  for (char c : text) w += (glyph(c).width + 1) * scale;
  return w > 0 ? w - scale : 0;
}

void draw_text(Plane<V3f>& image, std::string_view text, int x0, int y0, int scale,
               V3f colour) {
  for (char c : text) {
    const Glyph& g = glyph(c);
    for (int row = 0; row < kFontRows; ++row)
      for (int col = 0; col < g.width; ++col) {
        if (!((g.rows[static_cast<std::size_t>(row)] >> (g.width - 1 - col)) & 1))
          continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int x = x0 + col * scale + dx, y = y0 + row * scale + dy;
            if (x >= 0 && x < image.width() && y >= 0 && y < image.height())
              image(x, y) = colour;
          }
      }
    x0 += (g.width + 1) * scale;
  }
}

}  // namespace wt
