#pragma once
// The reader calls that the fuzzers drive (tools/fuzz/fuzz_*.cpp) and that
// tests/reliability/fuzz_regression_test replays on the kept inputs. Each returns true
// when the reader accepts the bytes and false when it refuses them with wt::Error;
// anything else that escapes (another exception, a crash, a sanitizer report) is a
// finding.
#include <cstddef>
#include <cstdint>
#include <string>

namespace wt::fuzz {

// OBJ text; the bytes after a line "#--mtl--" are written as m.mtl beside it (the seeds
// say "mtllib m.mtl").
bool obj(const std::uint8_t* data, std::size_t size);
// A camera path file's text (parse_path).
bool path(const std::uint8_t* data, std::size_t size);
// An OpenEXR file, read with read_exr.
bool exr(const std::uint8_t* data, std::size_t size);
// A PNG file, read with read_png.
bool png(const std::uint8_t* data, std::size_t size);

// The call for a target name: "obj", "path", "exr" or "png"; nullptr for another name.
using Target = bool (*)(const std::uint8_t*, std::size_t);
Target target(const std::string& name);

inline constexpr const char* kMtlSeparator = "\n#--mtl--\n";

}  // namespace wt::fuzz
