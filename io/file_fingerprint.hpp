#pragma once
// Content hashes for the run fingerprint: of a byte string, of a file, and of an OBJ file
// together with the MTL libraries it names (the materials change the pixels as much as
// the geometry does).
#include "engine/util/content_hash.hpp"

#include <cstdint>
#include <string>

namespace wt {

// Hash of the file's bytes; throws wt::Error naming the file when it cannot be read.
std::uint64_t file_hash(const std::string& path);
// The OBJ's bytes and those of every `mtllib` file beside it that exists (a missing one
// counts as its name only: the reader warns about it and uses defaults), and of the
// images their map_Kd statements name.
std::uint64_t obj_scene_hash(const std::string& obj_path);

}  // namespace wt
