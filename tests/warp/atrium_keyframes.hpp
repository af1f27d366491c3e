#pragma once
// Two keyframes of the atrium's path at 160x120 as the keyframe stage holds them: traced,
// with their warp shading planes (and, where hits_a and hits_b are given, the diffuse
// hits of their mirror and glass rays). Shared by the tests of the keyframes' shading
// lookups and of the derived frames that use them.
#include "engine/scene/builtin_scenes.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/tracer.hpp"

namespace wt::testing {

struct KeyframePair {
  Frame a, b;
};

inline KeyframePair atrium_keyframes(const Tracer& tracer, int ka, int kb,
                                     SecondaryHits* hits_a = nullptr,
                                     SecondaryHits* hits_b = nullptr) {
  const CameraPath path = atrium_path();
  KeyframePair k{Frame(ka, path.pose(ka).camera(160, 120)),
                 Frame(kb, path.pose(kb).camera(160, 120))};
  tracer.trace(k.a, hits_a);
  tracer.trace(k.b, hits_b);
  const WarpOptions warp = retexturing_warp(tracer);
  warp_shading(k.a, warp, k.a.shading);
  warp_shading(k.b, warp, k.b.shading);
  return k;
}

}  // namespace wt::testing
