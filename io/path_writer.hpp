#pragma once
// Writes a camera path as the path file format reads it (path_reader.hpp, INTERFACE.md),
// for a user to edit: `walkthrough path --scene FILE -o path.json`.
#include "engine/scene/camera_path.hpp"

#include <string>

namespace wt {

// The JSON text: {"fps": .., "keys": [{"frame", "eye", "target", "up", "fov"}, ...]}.
std::string path_json(const CameraPath& path);
// Written under a temporary name and renamed; throws wt::Error naming the file.
void write_path(const std::string& file, const CameraPath& path);

}  // namespace wt
