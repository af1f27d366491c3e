#pragma once
// Parsing of the option values that CLI11 cannot check by itself.
#include <CLI/CLI.hpp>

#include <string>

namespace wt {

struct ImageSize {
  int width = 640;
  int height = 480;
};
struct FrameRange {
  int first = 0;
  int last = -1;  // -1: to the end
};

// "640x480"; refuses zero, negative, and sizes past 16384 on a side or 2^28 pixels.
ImageSize parse_size(const std::string& text);
// "A-B" (0-based, inclusive) or "A"; refuses negative numbers and B < A.
FrameRange parse_frames(const std::string& text);

// A CLI11 check that refuses NaN and infinities (its range checks let NaN through).
CLI::Validator finite_number();

}  // namespace wt
