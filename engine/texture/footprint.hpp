#pragma once
// The area a sample covers on the surface it hits, for filtering a texture over it: ray
// differentials for primary samples, a ray cone for mirror and glass paths. The tracer
// and the warp's re-texturing compute it with the same functions, so that a pixel
// re-textured from the G-buffer gets the bits the tracer gave it.
#include "engine/scene/camera.hpp"
#include "engine/util/vector.hpp"

namespace wt {

// The parallelogram a sample covers on the hit's tangent plane: centred on the hit, with
// edges dpdx and dpdy (the moves of the hit from one sample position to the next; zero:
// a point sample).
struct Footprint {
  V3f dpdx{0, 0, 0};
  V3f dpdy{0, 0, 0};
};

// The footprint of a primary sample: the hit's tangent plane (unit normal n) cut by the
// rays through the neighbouring sample positions, to first order. wi: unit ray direction,
// t: hit distance along the camera-z-scaled ray (the depth), ex / ey: the world-space
// change of that ray's direction from one sample position to the next in x and y.
Footprint pixel_footprint(const V3f& wi, const V3f& n, float t, const V3f& ex,
                          const V3f& ey);
// The footprint of a primary sample of `camera` hitting a plane with unit normal n at
// `depth` along the unit direction wi, for sample positions `spacing` pixels apart: the
// ray differentials of one sample step (1 / focal per pixel) along the camera's right and
// down.
Footprint primary_footprint(const Camera& camera, const V3f& wi, const V3f& n,
                            float depth, float spacing);
// The footprint of a ray cone of `width` across the unit direction wi on the plane with
// unit normal n: a square across the ray, projected along wi.
Footprint cone_footprint(const V3f& wi, const V3f& n, float width);
// Per world axis, the root of the squared components of the edges: the width of the box
// with the variance of the parallelogram's projection on that axis.
V3f box_widths(const Footprint& f);

}  // namespace wt
