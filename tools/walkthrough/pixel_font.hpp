#pragma once
// A 3x5 pixel font for the labels the tools draw into pictures (the heat map's legend,
// the contact sheet's captions): digits, A-Z (lower case drawn as upper case) and
// . , ; : % - + = _ / ( ) and space. Characters it lacks are drawn as a space.
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

#include <string_view>

namespace wt {

constexpr int kFontRows = 5;  // a line's height at scale 1

// Pixels a text takes at `scale` (each font pixel a scale x scale square).
int text_width(std::string_view text, int scale);
// Draws text with its top left corner at (x, y); pixels outside the image are dropped.
void draw_text(Plane<V3f>& image, std::string_view text, int x, int y, int scale,
               V3f colour = V3f(1, 1, 1));

}  // namespace wt
