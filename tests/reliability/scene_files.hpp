#pragma once
// Small OBJ scenes and camera paths written as text by the reliability suites, and the
// check that a written EXR frame holds only the values INTERFACE.md allows.
#include "io/exr_io.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

namespace wt::testing {

// A closed axis-aligned box from lo to hi, faces wound outwards, one group.
inline std::string box_obj(double lo_x, double lo_y, double lo_z, double hi_x,
                           double hi_y, double hi_z, const std::string& group = "box",
                           int first_vertex = 1) {
  std::ostringstream o;
  o.precision(17);
  for (int i = 0; i < 8; ++i)
    o << "v " << (i & 1 ? hi_x : lo_x) << ' ' << (i & 2 ? hi_y : lo_y) << ' '
      << (i & 4 ? hi_z : lo_z) << '\n';
  o << "g " << group << '\n';
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    o << 'f';
    for (int v : f) o << ' ' << v + first_vertex;
    o << '\n';
  }
  return o.str();
}

// A two-key path from eye0/target0 at frame 0 to eye1/target1 at frame `last`.
inline std::string two_key_path(const std::string& eye0, const std::string& target0,
                                const std::string& eye1, const std::string& target1,
                                int last, double fov = 60) {
  std::ostringstream o;
  o << R"({"fps": 30, "keys": [{"frame": 0, "eye": [)" << eye0 << R"(], "target": [)"
    << target0 << R"(], "fov": )" << fov << R"(}, {"frame": )" << last << R"(, "eye": [)"
    << eye1 << R"(], "target": [)" << target1 << R"(], "fov": )" << fov << "}]}";
  return o.str();
}

// Empty when every plane is finite except Z, which may be +inf only where there is no
// geometry (id 0); otherwise the first offending value.
inline std::string nonfinite_report(const ExrImage& img) {
  const int w = img.color.width(), h = img.color.height();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::string at = " at (" + std::to_string(x) + ", " + std::to_string(y) + ")";
      const V3f c = img.color(x, y);
      if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
        return "colour not finite" + at;
      if (img.depth) {
        const float z = (*img.depth)(x, y);
        const std::uint32_t id = img.id ? (*img.id)(x, y) : 1u;
        if (std::isnan(z) || z == -INFINITY) return "Z is " + std::to_string(z) + at;
        if (std::isinf(z) && id != 0)
          return "Z is +inf on object " + std::to_string(id) + at;
        if (std::isfinite(z) && id == 0) return "Z is finite on the background" + at;
      }
      for (const auto& [name, plane] : img.channels)
        if (!std::isfinite(plane(x, y))) return name + " not finite" + at;
    }
  return "";
}

}  // namespace wt::testing
