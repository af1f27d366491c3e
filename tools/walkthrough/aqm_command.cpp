#include "tools/walkthrough/aqm_command.hpp"

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/frame/display.hpp"
#include "engine/util/error.hpp"
#include "io/exr_io.hpp"
#include "io/png_io.hpp"
#include "tools/walkthrough/exr_velocity.hpp"
#include "tools/walkthrough/heat_map.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <regex>

namespace wt {

namespace {

struct AqmSettings {
  std::string reference, test, flow, velocity, out, tracking = "pursuit";
  ViewingConditions viewing;
  bool json = false;
};

bool has_extension(const std::string& path, const char* ext) {
  if (path.size() < 4) return false;
  std::string tail = path.substr(path.size() - 4);
  std::transform(tail.begin(), tail.end(), tail.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return tail == ext;
}

Plane<V3f> read_image(const std::string& path) {
  if (has_extension(path, ".exr")) return read_exr(path).color;
  if (has_extension(path, ".png")) return read_png(path);
  throw Error("'" + path + "': expected an .exr or .png image");
}

Plane<V2f> read_flow_velocity(const std::string& path, int w, int h) {
  const ExrImage img = read_exr(path);
  if (img.color.width() != w || img.color.height() != h)
    throw Error("--flow '" + path + "': its size differs from the images'");
  return exr_velocity(img, "--flow '" + path + "'");
}

V2f parse_velocity(const std::string& text) {
  static const std::regex re(
      R"(\s*([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*,\s*([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    throw UsageError("--velocity '" + text +
                     "': expected vx,vy in pixels per frame, e.g. 2.5,0");
  const V2f v(std::stof(m[1].str()), std::stof(m[2].str()));
  if (!std::isfinite(v.x) || !std::isfinite(v.y))
    throw UsageError("--velocity '" + text + "': not finite");
  return v;
}

int run_aqm(AqmSettings s) {
  // The options by themselves, before any file is read: usage errors (exit status 2).
  try {
    s.viewing.tracking = parse_tracking(s.tracking);
    validate(s.viewing);
  } catch (const UsageError&) {
    throw;
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  if (!s.flow.empty() && !s.velocity.empty())
    throw UsageError("give --flow or --velocity, not both");
  if (!s.out.empty() && !has_extension(s.out, ".exr") && !has_extension(s.out, ".png"))
    throw UsageError("--out '" + s.out +
                     "': the map is written as .exr (probability, float) or .png (heat map)");
  if (!s.velocity.empty()) parse_velocity(s.velocity);
  const Plane<V3f> ref = read_image(s.reference), test = read_image(s.test);
  if (ref.width() != test.width() || ref.height() != test.height())
    throw Error("'" + s.reference + "' is " + std::to_string(ref.width()) + "x" +
                std::to_string(ref.height()) + " but '" + s.test + "' is " +
                std::to_string(test.width()) + "x" + std::to_string(test.height()));
  const auto t0 = std::chrono::steady_clock::now();
  AnimationQualityMetric metric(ref.width(), ref.height(), s.viewing);
  AqmResult r =
      s.flow.empty()
          ? metric.compare(ref, test,
                           s.velocity.empty() ? V2f(0, 0) : parse_velocity(s.velocity))
          : metric.compare(ref, test,
                           read_flow_velocity(s.flow, ref.width(), ref.height()));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!s.out.empty()) {
    if (has_extension(s.out, ".png")) {
      write_png(s.out,
                heat_map(ref, r.probability, static_cast<float>(s.viewing.exposure)));
    } else {
      Frame f(0, Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 60, ref.width(),
                                 ref.height()));
      for (std::size_t i = 0; i < f.color.size(); ++i) f.color[i] = V3f(r.probability[i]);
      ExrWriteOptions eo;
      eo.float_color = true;
      eo.extra["P"] = &r.probability;
      eo.extra["jnd"] = &r.jnd;
      write_exr(s.out, f, eo);
    }
  }
  if (s.json) {
    const nlohmann::json j = {{"max_probability", r.max_probability},
                              {"mean_probability", r.mean_probability},
                              {"share_above_75", r.share_above_1jnd},
                              {"share_above_9375", r.share_above_2jnd},
                              {"width", ref.width()},
                              {"height", ref.height()},
                              {"seconds", seconds},
                              {"viewing",
                               {{"ppd", s.viewing.ppd},
                                {"fps", s.viewing.fps},
                                {"peak", s.viewing.peak_luminance},
                                {"black_level", s.viewing.black_level},
                                {"ambient", s.viewing.ambient_lux},
                                {"exposure", s.viewing.exposure},
                                {"tracking", to_string(s.viewing.tracking)}}}};
    std::cout << j.dump() << std::endl;
  } else {
    std::printf(
        "viewing: %s\nmax P %.4f, mean P %.4f, share P >= 0.75 (1 JND) %.4f, share P >= "
        "0.9375 (2 JND) %.4f  (%.3f s)\n",
        describe(s.viewing).c_str(), r.max_probability, r.mean_probability,
        r.share_above_1jnd, r.share_above_2jnd, seconds);
  }
  return 0;
}

}  // namespace

void add_aqm_command(CLI::App& app, int* status) {
  auto settings = std::make_shared<AqmSettings>();
  AqmSettings& s = *settings;
  CLI::App* cmd = app.add_subcommand("aqm",
                                     "Animation Quality Metric: the probability of "
                                     "seeing the difference of TEST from REF");
  cmd->add_option("REF", s.reference, "reference frame (.exr or .png)")->required();
  cmd->add_option("TEST", s.test, "test frame (.exr or .png)")->required();
  cmd->add_option("--flow", s.flow,
                  "EXR with forward/backward flow channels: per-pixel velocity");
  cmd->add_option(
      "--velocity", s.velocity,
      "one velocity vx,vy for every pixel, in pixels per frame (default 0,0)");
  cmd->add_option("--ppd", s.viewing.ppd, "pixels per degree")->capture_default_str();
  cmd->add_option("--fps", s.viewing.fps, "frames per second of playback")
      ->capture_default_str();
  cmd->add_option("--peak", s.viewing.peak_luminance, "display peak luminance, cd/m^2")
      ->capture_default_str();
  cmd->add_option("--black-level", s.viewing.black_level,
                  "display luminance at value 0, cd/m^2")
      ->capture_default_str();
  cmd->add_option("--ambient", s.viewing.ambient_lux,
                  "room light on the screen, lux (1 % is reflected)")
      ->capture_default_str();
  cmd->add_option("--exposure", s.viewing.exposure, "display exposure")
      ->capture_default_str();
  cmd->add_option("--tracking", s.tracking, "eye tracking: pursuit, none or conservative")
      ->capture_default_str();
  cmd->add_option("--out", s.out,
                  "probability map: .exr (float P, jnd) or .png (heat map)");
  cmd->add_flag("--json", s.json, "print the figures as one JSON object");
  cmd->callback([settings, status] { *status = run_aqm(*settings); });
}

}  // namespace wt
