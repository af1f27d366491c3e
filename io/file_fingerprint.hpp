#pragma once
// Content hashes for the run fingerprint: of a byte string, of a file, and of an OBJ file
// together with the MTL libraries it names (the materials change the pixels as much as
// the geometry does).
#include <cstdint>
#include <string>
#include <string_view>

namespace wt {

// 64-bit FNV-1a: stable across machines and compilers (std::hash is not).
std::uint64_t content_hash(std::string_view bytes,
                           std::uint64_t seed = 0xcbf29ce484222325ull);
std::string hex64(std::uint64_t value);  // 16 lower-case hex digits

// Hash of the file's bytes; throws wt::Error naming the file when it cannot be read.
std::uint64_t file_hash(const std::string& path);
// The OBJ's bytes and those of every `mtllib` file beside it that exists (a missing one
// counts as its name only: the reader warns about it and uses defaults), and of the
// images their map_Kd statements name.
std::uint64_t obj_scene_hash(const std::string& obj_path);

}  // namespace wt
