#pragma once
#include "engine/run/run_memory.hpp"
#include "tools/walkthrough/scene_file_options.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace wt {

struct RenderSettings {
  std::string scene = "atrium";
  SceneFileArgs file;  // --scale, --up, --light
  std::string path_file;
  int length = 0;
  int repeat = 1;
  std::string frames;
  std::string chunk;  // "i/N", 1-based; excludes frames
  std::string size = "640x480";
  std::string mode = "hybrid";
  int key_every = 25;
  double split_share = 0.10;
  double object_share = 0.25;
  int min_group = 16;
  double ppd = 30;
  double fps = 0;  // 0: the path's
  double peak = 100;
  double black_level = 0.1;
  double ambient = 100;
  std::string tracking = "pursuit";
  int threads = 0;
  std::string memory = kDefaultMemory;
  std::string light_cache;  // empty: $WALKTHROUGH_LIGHT_CACHE, else none
  std::string out = "out/%04d.png";
  bool out_given = false;
  std::string pipe;
  bool y4m420 = false;
  std::string encode;
  bool float_color = false;
  std::string exr_channels = "all";
  bool png16 = false;
  float exposure = 1.0f;
  std::string stats_file;
  bool resume = false;
  bool overwrite = true;
  std::string filter = "coverage";
  std::string secondary_shading = "keyframes";
  std::string hole_shading = "middle";
  std::string edge_pixels = "trace";
  std::string traced_shading = "keyframes";
  std::string coverage_detection = "probes";
  bool no_filter = false;
  float sigma_space = 0.65f;
  float sigma_time = 2.0f;
  bool quiet = false;
  std::string progress = "auto";
  double progress_every = 10;
};

// Adds `render` to the program; the callback stores the exit status in *status.
void add_render_command(CLI::App& app, int* status);

}  // namespace wt
