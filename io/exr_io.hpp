#pragma once
// OpenEXR frames: colour R, G, B (half, or float on request), Z (float depth), id (uint),
// and any extra float planes (the flow channels of INTERFACE.md) by name. The camera
// goes in the header.
#include "engine/frame/frame.hpp"

#include <map>
#include <optional>
#include <string>

namespace wt {

struct ExrWriteOptions {
  bool float_color = false;
  bool geometry = true;  // the Z and id channels (false: colour and `extra` only)
  std::map<std::string, const Plane<float>*> extra;  // e.g. "forward.u"
  const Plane<V3f>* color =
      nullptr;  // written instead of the frame's colour (e.g. filtered)
  std::map<std::string, std::string> text;  // string attributes of the header
};

// Written under a temporary name and renamed; throws wt::Error naming the file.
void write_exr(const std::string& path, const Frame& frame,
               const ExrWriteOptions& options = {});

struct ExrImage {
  Plane<V3f> color;
  std::optional<Plane<float>> depth;
  std::optional<Plane<std::uint32_t>> id;
  std::map<std::string, Plane<float>> channels;  // every other channel, as float
  std::optional<Camera> camera;                  // when the header has one of ours
  std::map<std::string, std::string> text;       // the header's string attributes
};

// Throws wt::Error naming the file when it is missing, not an EXR, truncated, lacks
// R, G, B, or has a data window other than its display window.
ExrImage read_exr(const std::string& path);
// The header's string attributes only, without reading the pixels (the file must be
// complete); throws wt::Error as read_exr.
std::map<std::string, std::string> read_exr_text(const std::string& path);

}  // namespace wt
