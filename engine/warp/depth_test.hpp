#pragma once
// The depth test shared by the warp's splats, the blend of two warps and the flow's
// visibility: two samples lie on the same surface when their depths at the same pixel
// centre agree within a relative tolerance plus a slope term.
//
// Depths are compared at the pixel centre after carrying each sample along its own
// surface's inverse-depth plane (1 / z is affine in image coordinates on a plane), so a
// slanted plane compares exactly; the slope term (a fraction of a pixel times the depth
// change per pixel) absorbs what that linear model misses on curved surfaces, at creases
// and at grazing angles, where one pixel spans a large depth range. The relative part
// (1 % by default, PLAN.md says 1-2 %) covers float depth and shading-normal noise.

namespace wt {

struct DepthTolerance {
  float relative = 0.01f;      // of the depth
  float slope_pixels = 0.25f;  // times the depth change per pixel (|dz/du| + |dz/dv|)
};

// In inverse depth (delta = 1 / z, 0 = background): equal backgrounds match, a surface
// never matches the background.
inline bool same_surface_inverse(float delta_a, float slope_a, float delta_b,
                                 float slope_b, const DepthTolerance& t) {
  if ((delta_a == 0.0f) != (delta_b == 0.0f)) return false;
  const float diff = delta_a > delta_b ? delta_a - delta_b : delta_b - delta_a;
  const float hi = delta_a > delta_b ? delta_a : delta_b;
  const float slope = slope_a > slope_b ? slope_a : slope_b;
  return diff <= t.relative * hi + t.slope_pixels * slope;
}

}  // namespace wt
