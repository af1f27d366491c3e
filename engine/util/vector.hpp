#pragma once
// The vector types every stage shares (Imath's, as OpenEXR uses them), and the luminance
// of a linear Rec. 709 colour.
#include <Imath/ImathVec.h>

namespace wt {

using Imath::V2d;
using Imath::V2f;
using Imath::V3d;
using Imath::V3f;

inline float luminance(const V3f& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

}  // namespace wt
