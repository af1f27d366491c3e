#pragma once
// Camera path files (JSON), see INTERFACE.md:
// {"fps": 30, "keys": [{"frame": 0, "eye": [..], "target": [..], "up": [..], "fov": 60},
// ...]} A key may give "time" in seconds instead of "frame" (frame = time * fps).
#include "engine/scene/camera_path.hpp"

#include <string>

namespace wt {

// Throws wt::Error naming the file and the key on a missing file, malformed JSON, a
// missing or non-numeric field, NaN/Inf, fewer than two keys, duplicate frames, a
// zero-length path, or fov outside (0, 180).
CameraPath read_path(const std::string& path);
CameraPath parse_path(const std::string& json_text, const std::string& origin);

}  // namespace wt
