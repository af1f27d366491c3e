#include "tools/cli/option_values.hpp"

#include "engine/util/error.hpp"

#include <cmath>
#include <regex>

namespace wt {

static long long parse_count(const std::string& digits, const std::string& what) {
  if (digits.size() > 9) throw UsageError(what + ": number too large");
  return std::stoll(digits);
}

ImageSize parse_size(const std::string& text) {
  static const std::regex re(R"(\s*(\d+)\s*[xX]\s*(\d+)\s*)");
  std::smatch m;
  const std::string what = "--size '" + text + "'";
  if (!std::regex_match(text, m, re))
    throw UsageError(what + ": expected WxH with positive integers, e.g. 640x480");
  const long long w = parse_count(m[1].str(), what), h = parse_count(m[2].str(), what);
  if (w <= 0 || h <= 0) throw UsageError(what + ": width and height must be at least 1");
  if (w > 16384 || h > 16384 || w * h > (1ll << 28))
    throw UsageError(what + ": too large (at most 16384 on a side and 2^28 pixels)");
  return {static_cast<int>(w), static_cast<int>(h)};
}

FrameRange parse_frame_range(const std::string& text) {
  static const std::regex range(R"(\s*(\d+)\s*-\s*(\d+)\s*)"), single(R"(\s*(\d+)\s*)");
  std::smatch m;
  const std::string what = "--frames '" + text + "'";
  if (std::regex_match(text, m, range)) {
    FrameRange r{static_cast<int>(parse_count(m[1].str(), what)),
                 static_cast<int>(parse_count(m[2].str(), what))};
    if (r.last < r.first) throw UsageError(what + ": the range is out of order (B < A)");
    return r;
  }
  if (std::regex_match(text, m, single)) {
    const int f = static_cast<int>(parse_count(m[1].str(), what));
    return {f, f};
  }
  throw UsageError(what + ": expected A-B, 0-based and inclusive, e.g. 0-99");
}

// CLI11's range checks let NaN through (every comparison with it is false).
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v)) return std::string();
        } catch (const std::exception&) {
        }
        return std::string("expected a finite number, got '") + text + "'";
      },
      "FINITE");
}

void add_runs_option(CLI::App& app, int& runs) {
  app.add_option("--runs", runs, "timed runs (medians)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
}

void add_threads_option(CLI::App& app, int& threads) {
  app.add_option("--threads", threads, "threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
}

void add_scene_options(CLI::App& app, SceneArgs& args) {
  app.add_option("--scene", args.scene, "atrium, cornell or an OBJ file")
      ->capture_default_str();
  app.add_option("--scale", args.scale, "OBJ: scale to metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  app.add_option("--size", args.size, "image size WxH")->capture_default_str();
}

}  // namespace wt
