#pragma once
// The picture a user opens first after an unattended render: every Nth frame of a folder
// as a thumbnail with its number and kind (keyframe, derived with its traced share),
// under a header that names the run. Pure layout: the files are read by `walkthrough
// sheet` (sheet_command.cpp).
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

#include <string>
#include <vector>

namespace wt {

struct SheetThumbnail {
  Plane<V3f> image;     // display values in [0, 1], linear light
  std::string caption;  // e.g. "37 KEY" or "38 DERIVED 12%"
  bool key = false;     // drawn with a keyframe's border
};

struct SheetLayout {
  int columns = 6;
  int margin = 8;  // pixels around and between the thumbnails
};

// The thumbnail of a frame: area-weighted box average to `width` (the height keeps the
// aspect ratio, at least 1), of display values (the caller clamps them).
Plane<V3f> thumbnail(const Plane<V3f>& display, int width);

// Header lines on top, then the thumbnails row by row with their captions below; the
// sheet is as wide as `columns` thumbnails of the widest one.
Plane<V3f> contact_sheet(const std::vector<std::string>& header,
                         const std::vector<SheetThumbnail>& thumbnails,
                         const SheetLayout& layout = {});

// Colours of the sheet (display values), for a test that reads the picture back.
V3f sheet_key_colour();
V3f sheet_background();

}  // namespace wt
