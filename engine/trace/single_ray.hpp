#pragma once
// One incoherent ray (secondary rays, the indirect light's gather): Embree's ray-hit
// record set up from an origin and a direction, traced to the first hit.
#include <Imath/ImathVec.h>
#include <embree3/rtcore.h>

#include <limits>

namespace wt {

// rh.hit.geomID is RTC_INVALID_GEOMETRY_ID when the ray hits nothing.
inline RTCRayHit intersect_incoherent(RTCScene scene, const Imath::V3f& origin,
                                      const Imath::V3f& direction) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  RTCRayHit rh{};
  rh.ray.org_x = origin.x;
  rh.ray.org_y = origin.y;
  rh.ray.org_z = origin.z;
  rh.ray.dir_x = direction.x;
  rh.ray.dir_y = direction.y;
  rh.ray.dir_z = direction.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &context, &rh);
  return rh;
}

}  // namespace wt
