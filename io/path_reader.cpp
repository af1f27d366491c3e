#include "io/path_reader.hpp"

#include "engine/util/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wt {

using nlohmann::json;

namespace {

// A finite number; JSON has no NaN, but 1e400 parses as infinity.
double number(const json& v, const std::string& where, const char* field) {
  if (!v.is_number()) throw Error(where + ": '" + field + "' must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Error(where + ": '" + field + "' is not finite");
  return d;
}

Imath::V3d vec3(const json& v, const std::string& where, const char* field) {
  if (!v.is_array() || v.size() != 3)
    throw Error(where + ": '" + field + "' must be an array of 3 numbers");
  return {number(v[0], where, field), number(v[1], where, field),
          number(v[2], where, field)};
}

PathKey parse_key(const json& k, double fps, const std::string& where) {
  if (!k.is_object()) throw Error(where + ": must be an object");
  // Unknown fields are refused: a misspelt "fvo" would otherwise be silently ignored.
  for (const auto& item : k.items()) {
    const std::string& f = item.key();
    if (f != "frame" && f != "time" && f != "eye" && f != "target" && f != "up" &&
        f != "fov")
      throw Error(where + ": unknown field '" + f +
                  "' (expected frame or time, eye, target, up, fov)");
  }
  const bool has_frame = k.contains("frame"), has_time = k.contains("time");
  if (has_frame == has_time)
    throw Error(where + ": give exactly one of 'frame' and 'time'");
  PathKey key;
  key.frame = has_frame ? number(k["frame"], where, "frame")
                        : number(k["time"], where, "time") * fps;
  if (!k.contains("eye")) throw Error(where + ": missing 'eye'");
  if (!k.contains("target")) throw Error(where + ": missing 'target'");
  key.eye = vec3(k["eye"], where, "eye");
  key.target = vec3(k["target"], where, "target");
  if (k.contains("up")) key.up = vec3(k["up"], where, "up");
  if (k.contains("fov")) key.fov = number(k["fov"], where, "fov");
  return key;
}

// nlohmann refuses 1e400 with "number overflow parsing '1e400'" and no position: find the
// literal in the text to name its line.
std::string overflow_message(const std::string& text, const std::string& what) {
  const auto open = what.find('\''), close = what.rfind('\'');
  if (open == std::string::npos || close <= open) return what;
  const std::string literal = what.substr(open + 1, close - open - 1);
  const auto at = text.find(literal);
  if (at == std::string::npos) return what;
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  return "line " + std::to_string(line) + ": number " + literal + " is out of range";
}

}  // namespace

CameraPath parse_path(const std::string& text, const std::string& origin) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // what() reads "[json.exception.parse_error.101] parse error at line L, column C:
    // ...".
    std::string msg = e.what();
    if (const auto cut = msg.find("] "); cut != std::string::npos) msg.erase(0, cut + 2);
    throw Error(origin + ": invalid JSON at byte " + std::to_string(e.byte) + ": " + msg);
  } catch (const json::exception& e) {
    throw Error(origin + ": invalid JSON: " + overflow_message(text, e.what()));
  }
  if (!doc.is_object()) throw Error(origin + ": a camera path must be a JSON object");
  for (const auto& item : doc.items())
    if (item.key() != "fps" && item.key() != "keys")
      throw Error(origin + ": unknown field '" + item.key() + "' (expected fps, keys)");
  double fps = 30.0;
  if (doc.contains("fps")) {
    fps = number(doc["fps"], origin, "fps");
    if (fps <= 0) throw Error(origin + ": 'fps' must be > 0");
  }
  if (!doc.contains("keys") || !doc["keys"].is_array())
    throw Error(origin + ": missing 'keys' array");
  const json& list = doc["keys"];
  std::vector<PathKey> keys;
  keys.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i)
    keys.push_back(parse_key(list[i], fps, origin + ": key " + std::to_string(i)));
  return CameraPath(std::move(keys), fps, origin);
}

CameraPath read_path(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(path + ": no such camera path file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw Error(path + ": cannot read camera path file");
  return parse_path(text.str(), path);
}

}  // namespace wt
