#pragma once
// The area a sample covers on the surface it hits, for filtering a texture over it: ray
// differentials for primary samples, carried through mirror and glass paths by the
// integrator (engine/trace/surface.hpp, RayDifferential). The tracer
// and the warp's re-texturing compute it with the same functions, so that a pixel
// re-textured from the G-buffer gets the bits the tracer gave it.
#include "engine/scene/camera.hpp"
#include "engine/util/vector.hpp"

#include <cmath>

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

// Moves in the plane of a triangle with edges e1 = p1 - p0 and e2 = p2 - p0, as
// barycentric changes (a, b) with a e1 + b e2 = d, by least squares (the 2 x 2 Gram
// system, in double: a sliver's determinant is mostly rounding in float). A degenerate
// triangle (valid() false) maps every move to (0, 0).
class TriangleMoves {
 public:
  TriangleMoves(const V3f& e1, const V3f& e2)
      : e1_(e1), e2_(e2), g11_(e1.dot(e1)), g12_(e1.dot(e2)), g22_(e2.dot(e2)) {
    det_ = g11_ * g22_ - g12_ * g12_;
    valid_ = det_ > 1e-12 * g11_ * g22_ && std::isfinite(det_);
  }
  bool valid() const { return valid_; }
  // (a, b) for the move d.
  Imath::V2d operator()(const V3f& d) const {
    if (!valid_) return {0, 0};
    const double r1 = e1_.dot(d), r2 = e2_.dot(d);
    return {(g22_ * r1 - g12_ * r2) / det_, (g11_ * r2 - g12_ * r1) / det_};
  }

 private:
  V3f e1_, e2_;
  double g11_, g12_, g22_, det_ = 0;
  bool valid_ = false;
};

// n . wi kept at least 1e-8 from zero (with its sign): tangent rays give huge but finite
// footprints.
float safe_cosine(const V3f& wi, const V3f& n);
// An offset u across a ray (unit direction wi) slid along the ray onto the plane with
// unit normal n (c = safe_cosine(wi, n)): u - wi (n.u) / (n.wi), in the form (c u - wi
// (n.u)) / c, where a component along an axis-aligned normal cancels exactly (the floor
// at y = 0 is a cell boundary in y: any width there would grey it).
V3f onto_plane(const V3f& u, const V3f& wi, const V3f& n, float c);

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
// The change of a camera's z-scaled ray direction from one sample position to the next
// in x and y, for positions `spacing` pixels apart.
void sample_steps(const Camera& camera, float spacing, V3f& ex, V3f& ey);
Footprint primary_footprint(const Camera& camera, const V3f& wi, const V3f& n,
                            float depth, float spacing);
// Per world axis, the root of the squared components of the edges: the width of the box
// with the variance of the parallelogram's projection on that axis.
V3f box_widths(const Footprint& f);
// The side of a square of the footprint's area, as a record's footprint is measured
// (SecondaryHit::footprint): the geometric mean of its two steps.
inline float footprint_size(const Footprint& f) {
  return std::sqrt(f.dpdx.length() * f.dpdy.length());
}

}  // namespace wt
