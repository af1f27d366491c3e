#include "engine/aqm/viewing_conditions.hpp"

#include <cmath>
#include <sstream>

#include "engine/util/error.hpp"

namespace wt {

const char* to_string(Tracking t) {
  switch (t) {
    case Tracking::Pursuit: return "pursuit";
    case Tracking::None: return "none";
    case Tracking::Conservative: return "conservative";
  }
  return "?";
}

Tracking parse_tracking(std::string_view word) {
  if (word == "pursuit") return Tracking::Pursuit;
  if (word == "none") return Tracking::None;
  if (word == "conservative") return Tracking::Conservative;
  throw Error("--tracking: '" + std::string(word) +
              "' is not one of pursuit, none, conservative");
}

std::string describe(const ViewingConditions& v) {
  std::ostringstream s;
  s << "ppd " << v.ppd << ", fps " << v.fps << ", peak " << v.peak_luminance
    << " cd/m^2, black " << v.black_level << " cd/m^2, ambient " << v.ambient_lux
    << " lux, exposure " << v.exposure << ", tracking " << to_string(v.tracking);
  return s.str();
}

void validate(const ViewingConditions& v) {
  // zero_allowed: ">= 0" rather than "> 0".
  auto check = [](double x, const char* name, bool zero_allowed) {
    if (std::isfinite(x) && (x > 0 || (zero_allowed && x == 0))) return;
    std::ostringstream s;
    s << "aqm: " << name << " must be a finite number " << (zero_allowed ? ">= 0" : "> 0")
      << ", got " << x;
    throw Error(s.str());
  };
  check(v.ppd, "--ppd (pixels per degree)", false);
  check(v.fps, "--fps (frames per second)", false);
  check(v.peak_luminance, "--peak (display peak luminance, cd/m^2)", false);
  check(v.exposure, "--exposure", true);
  check(v.black_level, "--black-level (display black, cd/m^2)", true);
  check(v.ambient_lux, "--ambient (illuminance on the screen, lux)", true);
  if (v.black_level >= v.peak_luminance) {
    std::ostringstream s;
    s << "aqm: --black-level (" << v.black_level
      << " cd/m^2) must be below the display peak (" << v.peak_luminance << " cd/m^2)";
    throw Error(s.str());
  }
}

}  // namespace wt
