#pragma once
// What a primary ray through one image point finds: the object id (0: background) and the
// depth (camera z; +inf for the background). The tracer fills it; the antialiasing reads
// it. Followed through mirrors and glass (Tracer::visible_surfaces), it is the surface
// at the end of the specular chain: `bounces` mirror and glass hits before it, and the
// path's length in metres as its depth.
#include <cstdint>
#include <limits>

namespace wt {

struct PrimaryHit {
  std::uint32_t id = 0;
  float depth = std::numeric_limits<float>::infinity();
  std::uint8_t bounces = 0;  // 0: seen directly
};

}  // namespace wt
