#pragma once
// A pixel's image velocity in pixels per frame from its flow to the next and previous
// frames (INTERFACE.md): (forward - backward) / 2 where both are valid, else the valid
// one (forward, or minus backward), else 0.
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

namespace wt {

inline V2f image_velocity(V2f forward, bool forward_valid, V2f backward,
                          bool backward_valid) {
  if (forward_valid && backward_valid) return (forward - backward) * 0.5f;
  if (forward_valid) return forward;
  if (backward_valid) return -backward;
  return V2f(0.0f, 0.0f);
}

// The same for whole planes (u, v components and 0/1 validity as EXR stores them).
inline Plane<V2f> image_velocity(const Plane<float>& fu, const Plane<float>& fv,
                                 const Plane<float>& f_valid, const Plane<float>& bu,
                                 const Plane<float>& bv, const Plane<float>& b_valid) {
  Plane<V2f> v(fu.width(), fu.height());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = image_velocity({fu[i], fv[i]}, f_valid[i] > 0.5f, {bu[i], bv[i]},
                          b_valid[i] > 0.5f);
  return v;
}

}  // namespace wt
