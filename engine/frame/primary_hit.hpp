#pragma once
// What a primary ray through one image point finds: the object id (0: background) and the
// depth (camera z; +inf for the background). The tracer fills it; the antialiasing reads
// it.
#include <cstdint>
#include <limits>

namespace wt {

struct PrimaryHit {
  std::uint32_t id = 0;
  float depth = std::numeric_limits<float>::infinity();
};

}  // namespace wt
