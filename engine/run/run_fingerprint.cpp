#include "engine/run/run_fingerprint.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "engine/run/render_run.hpp"
#include "io/file_fingerprint.hpp"

#ifndef WT_VERSION
#define WT_VERSION "unknown"
#endif
#include "git_commit.hpp"  // WT_GIT_COMMIT, written at build time (git_commit.cmake)

namespace wt {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

std::map<std::string, std::string> parse_lines(const std::string& text,
                                               std::vector<std::string>* order) {
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    if (order && std::find(order->begin(), order->end(), key) == order->end())
      order->push_back(key);
    values[key] = line.substr(eq + 1);
  }
  return values;
}

}  // namespace

std::map<std::string, std::string> fingerprint_fields(const std::string& text) {
  return parse_lines(text, nullptr);
}

const char* program_version() { return WT_VERSION " (git " WT_GIT_COMMIT ")"; }

RunFingerprint run_fingerprint(const RunOptions& o, double fps) {
  std::ostringstream t;
  t << "program=walkthrough " << program_version() << '\n';
  std::error_code ec;
  if (std::filesystem::is_regular_file(o.scene, ec))
    t << "scene=obj " << hex64(obj_scene_hash(o.scene)) << " scale "
      << number(o.obj.scale) << " up " << (o.obj.up == UpAxis::Z ? 'z' : 'y') << '\n';
  else
    t << "scene=" << o.scene << '\n';
  t << "light=" << to_string(o.obj.light) << '\n';
  t << "path="
    << (o.path_file.empty() ? "the scene's own" : hex64(file_hash(o.path_file)))
    << " length " << o.length << " repeat " << o.repeat << '\n';
  t << "mode=" << mode_name(o.mode) << '\n';
  t << "size=" << o.width << 'x' << o.height << '\n';
  t << "key_every=" << o.key_every << '\n';
  t << "placement=split " << number(o.placement.split_share) << " holes "
    << number(o.placement.split_hole_share) << " object "
    << number(o.placement.object_share) << " group " << o.placement.min_group << '\n';
  const ViewingConditions& v = o.viewing;
  t << "viewing=ppd " << number(v.ppd) << " fps " << number(fps) << " peak "
    << number(v.peak_luminance) << " black " << number(v.black_level) << " ambient "
    << number(v.ambient_lux) << " exposure " << number(v.exposure) << " tracking "
    << to_string(v.tracking) << '\n';
  t << "antialiasing=" << antialiasing_name(o.antialiasing) << " sigma "
    << number(o.sigma_space) << ' ' << number(o.sigma_time) << " detection "
    << coverage_detection_name(o.coverage_detection) << '\n';
  t << "secondary_shading="
    << (!o.keyframe_shading      ? "trace"
        : o.keyframe_reflections ? "keyframes"
                                 : "pixels")
    << '\n';
  t << "hole_shading=" << (o.keyframe_shading && o.middle_shading ? "middle" : "trace")
    << '\n';
  t << "edge_pixels=" << (o.trace_edges ? "trace" : "warp") << '\n';
  t << "traced_shading="
    << (o.keyframe_shading && o.traced_from_keyframes ? "keyframes" : "trace") << '\n';
  t << "encoding=" << (o.float_color ? "exr float" : "exr half")
    << (o.exr_channels == ExrChannels::Color ? " colour only" : "") << ", png "
    << (o.png16 ? 16 : 8) << '\n';
  RunFingerprint f;
  f.text = t.str();
  f.hash = hex64(content_hash(f.text));
  return f;
}

std::vector<std::string> fingerprint_differences(const std::string& from,
                                                 const std::string& to) {
  std::vector<std::string> order;
  const auto a = parse_lines(from, &order);
  const auto b = parse_lines(to, &order);
  std::vector<std::string> out;
  for (const std::string& key : order) {
    const auto ia = a.find(key), ib = b.find(key);
    const std::string va = ia == a.end() ? "(none)" : ia->second;
    const std::string vb = ib == b.end() ? "(none)" : ib->second;
    if (va != vb) out.push_back(key + ": " + va + " -> " + vb);
  }
  return out;
}

}  // namespace wt
