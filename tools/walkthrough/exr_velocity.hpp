#pragma once
// A frame's image velocity from the flow channels `render` writes into its EXR
// (INTERFACE.md), for the metric: shared by `aqm --flow` and `bench`.
#include "engine/frame/image_velocity.hpp"
#include "engine/util/error.hpp"
#include "io/exr_io.hpp"

#include <cmath>
#include <string>

namespace wt {

// what names the file in messages, e.g. "--flow 'f.exr'". Throws wt::Error for a missing
// flow channel or a non-finite value.
inline Plane<V2f> exr_velocity(const ExrImage& img, const std::string& what) {
  auto channel = [&](const char* name) -> const Plane<float>& {
    const auto it = img.channels.find(name);
    if (it == img.channels.end()) throw Error(what + ": no channel " + std::string(name));
    return it->second;
  };
  Plane<V2f> v = image_velocity(channel("forward.u"), channel("forward.v"),
                                channel("forward.valid"), channel("backward.u"),
                                channel("backward.v"), channel("backward.valid"));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i].x) || !std::isfinite(v[i].y))
      throw Error(what + ": non-finite flow at pixel " + std::to_string(i));
  return v;
}

}  // namespace wt
