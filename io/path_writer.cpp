#include "io/path_writer.hpp"

#include "engine/util/error.hpp"
#include "io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

namespace wt {

std::string path_json(const CameraPath& path) {
  using nlohmann::json;
  const auto vec = [](const Imath::V3d& v) { return json::array({v.x, v.y, v.z}); };
  json keys = json::array();
  for (const PathKey& k : path.keys())
    keys.push_back({{"frame", k.frame},
                    {"eye", vec(k.eye)},
                    {"target", vec(k.target)},
                    {"up", vec(k.up)},
                    {"fov", k.fov}});
  return json{{"fps", path.fps()}, {"keys", keys}}.dump(1) + "\n";
}

void write_path(const std::string& file, const CameraPath& path) {
  const std::string text = path_json(path);
  write_atomically(file, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error("'" + file + "': cannot write (the disk is full?)");
  });
}

}  // namespace wt
