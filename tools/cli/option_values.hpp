#pragma once
// Option values that CLI11 cannot check by itself, shared by every program under tools/.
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
// "A-B" (0-based, inclusive) or "A"; refuses negative numbers and B < A. (Render takes
// lists and steps too: engine/run/frame_selection.hpp.)
FrameRange parse_frame_range(const std::string& text);

// The options of every bench program that renders a scene: --scene, --scale, --size.
struct SceneArgs {
  std::string scene = "atrium";  // atrium, cornell or an OBJ file
  double scale = 1;              // OBJ: to metres
  std::string size = "640x480";  // parse_size()
};
void add_scene_options(CLI::App& app, SceneArgs& args);

// A bench's --runs (timed runs for the medians, 1-1000) and --threads (1-1024).
void add_runs_option(CLI::App& app, int& runs);
void add_threads_option(CLI::App& app, int& threads);

// A CLI11 check that refuses NaN and infinities (its range checks let NaN through).
CLI::Validator finite_number();

}  // namespace wt
