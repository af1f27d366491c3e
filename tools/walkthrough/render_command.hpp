#pragma once
#include <CLI/CLI.hpp>

#include <string>

namespace wt {

struct RenderSettings {
  std::string scene = "atrium";
  double scale = 1.0;
  std::string up = "y";
  std::string path_file;
  int length = 0;
  int repeat = 1;
  std::string frames;
  std::string size = "640x480";
  std::string mode = "trace";
  int key_every = 25;
  int threads = 0;
  std::string out = "out/%04d.png";
  bool float_color = false;
  bool png16 = false;
  float exposure = 1.0f;
  std::string stats_file;
  bool resume = false;
  bool no_filter = false;
  float sigma_space = 0.65f;
  float sigma_time = 2.0f;
  bool quiet = false;
};

// Adds `render` to the program; the callback stores the exit status in *status.
void add_render_command(CLI::App& app, int* status);

}  // namespace wt
