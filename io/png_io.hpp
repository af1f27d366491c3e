#pragma once
// PNG frames for people: the sRGB encoding of the display value (INTERFACE.md), 8 bits or
// 16 bits per channel.
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

#include <map>
#include <string>

namespace wt {

struct PngWriteOptions {
  int bits = 8;  // 8 or 16
  float exposure = 1.0f;
  std::map<std::string, std::string> text;  // tEXt chunks (keys: 1-79 Latin-1 bytes)
};

// Written under a temporary name and renamed; throws wt::Error naming the file.
void write_png(const std::string& path, const Plane<V3f>& linear_rgb,
               const PngWriteOptions& options = {});

// Decodes sRGB to linear RGB in [0, 1] (grey, palette and alpha are converted; alpha is
// dropped). Throws wt::Error naming the file when it is missing, not a PNG, or truncated.
Plane<V3f> read_png(const std::string& path);
// The text chunks before the image data, without decoding it; throws wt::Error as
// read_png.
std::map<std::string, std::string> read_png_text(const std::string& path);

}  // namespace wt
