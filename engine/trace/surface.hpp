#pragma once
// What shading needs to know about a ray's hit point.
#include "engine/scene/camera.hpp"
#include "engine/scene/scene.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

// The parallelogram a sample covers on the hit's tangent plane: centred on the hit, with
// edges dpdx and dpdy (the moves of the hit from one sample position to the next; zero:
// a point sample).
struct Footprint {
  V3f dpdx{0, 0, 0};
  V3f dpdy{0, 0, 0};
};

struct SurfacePoint {
  V3f position;
  V3f geometric_normal;  // unit, on the side the ray came from
  V3f shading_normal;    // unit, interpolated, on the same side as geometric_normal
  bool entering = true;  // the ray hit the side the mesh's winding calls outside
  bool back_side = false;  // shading_normal is the reverse of the mesh's vertex normals
  std::uint32_t object = 0;  // index into Scene::objects
  std::uint32_t primitive = 0;
  float u = 0, v = 0;        // barycentrics of vertices 1 and 2
  const Material* material = nullptr;
  // The sample's footprint, for the pattern's prefilter. cone_width / cone_spread: the ray
  // cone across the ray at this point (metres) and its growth per metre of path, for the
  // secondary rays spawned here.
  Footprint footprint;
  float cone_width = 0, cone_spread = 0;
};

SurfacePoint surface_at(const Scene& scene, std::uint32_t object, std::uint32_t primitive, float u, float v,
                        const V3f& ray_direction);

// Albedo at a world point, with the material's procedural pattern box-filtered over the
// footprint (none: the pattern's value at p).
V3f albedo_at(const Material& m, const V3f& p, const Footprint& footprint = {});
// Where a surface point reads its pattern: a hair (a thousandth of the period) inside the
// surface, behind `facing_normal` (toward the ray's side). A 3D pattern has cell walls on
// planes such as the floor's; there the point's rounding would pick either cell, and a
// point recomputed from a depth (the warp's) must pick the cell the tracer picked.
V3f pattern_point(const Material& m, const V3f& p, const V3f& facing_normal);
// The pattern's mean: what the indirect light sees (it needs no detail finer than a vertex).
V3f mean_albedo(const Material& m);

// The mean over [x - w/2, x + w/2] of the square wave that is +1 on [2kh, (2k+1)h) and -1
// on [(2k+1)h, (2k+2)h): the 1D factor of the tiles, in closed form (w = 0: its value at x).
double box_filtered_square_wave(double x, double h, double w);
// The same with the residual of a box wider than two periods faded out (the mean, 0, is
// reached at four periods); NaN or infinite widths give 0.
double filtered_square_wave(double x, double h, double w);

// The footprint of a primary sample: the hit's tangent plane (unit normal n) cut by the
// rays through the neighbouring sample positions, to first order. wi: unit ray direction,
// t: hit distance along the camera-z-scaled ray (the depth), ex / ey: the world-space
// change of that ray's direction from one sample position to the next in x and y.
Footprint pixel_footprint(const V3f& wi, const V3f& n, float t, const V3f& ex, const V3f& ey);
// The footprint of a primary sample of `camera` hitting a plane with unit normal n at
// `depth` along the unit direction wi, for sample positions `spacing` pixels apart: the
// ray differentials of one sample step (1 / focal per pixel) along the camera's right and down.
Footprint primary_footprint(const Camera& camera, const V3f& wi, const V3f& n, float depth, float spacing);
// The albedo the tracer gives the primary sample through image point (u, v) of `camera`
// that hits a surface with unit normal n at `depth` (camera z) - the pattern filtered over
// that pixel's footprint when `prefilter` - computed from the G-buffer alone, without a ray.
V3f primary_albedo(const Material& m, const Camera& camera, double u, double v, float depth, const V3f& n, bool prefilter);
// The footprint of a ray cone of `width` across the unit direction wi on the plane with
// unit normal n: a square across the ray, projected along wi.
Footprint cone_footprint(const V3f& wi, const V3f& n, float width);
// Per world axis, the root of the squared components of the edges: the width of the box
// with the variance of the parallelogram's projection on that axis.
V3f box_widths(const Footprint& f);

inline float luminance(const V3f& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// A ray origin moved off the surface along the normal by an amount relative to the
// coordinates' magnitude: a fixed epsilon re-hits the surface far from the origin.
inline V3f offset_origin(const V3f& p, const V3f& n) {
  const float scale = std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return p + n * (2e-5f * scale);
}

}  // namespace wt
