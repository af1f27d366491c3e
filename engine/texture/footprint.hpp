#pragma once
// The area a sample covers on the surface it hits, for filtering a texture over it: ray
// differentials for primary samples, carried through mirror and glass paths by the
// integrator (engine/trace/surface.hpp, RayDifferential). The tracer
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
  // The pattern's box filter cuts the parallelogram into taps x taps parts, each filtered
  // by the box of its own widths, so that a sheared or rotated footprint keeps close to
  // its shape (engine/texture/pattern.cpp). Primary samples: 2, as the reference's
  // sub-samples; secondary rays: kSecondaryTaps.
  int taps = 2;
};
// What a mirror's or a lens's footprint is cut into: a curved surface shears it, and
// with 2 x 2 its boxes blur the floor seen through the glass sphere. Measured on the
// atrium (320x240, frames 0-49, `--mode trace`, static AQM against the reference, mean
// share above 1 JND): 1.114 % with 2, 1.036 % with 4, for 0.7 % more time.
inline constexpr int kSecondaryTaps = 4;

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
// Per world axis, the root of the squared components of the edges: the width of the box
// with the variance of the parallelogram's projection on that axis.
V3f box_widths(const Footprint& f);

}  // namespace wt
