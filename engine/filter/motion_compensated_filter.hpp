#pragma once
// Motion-compensated spatio-temporal antialiasing (the paper, section 4; PLAN.md,
// "Motion-compensated antialiasing"): each final frame is low-pass filtered by a
// separable Gaussian, in time along each pixel's trajectory and then in space. Frames are
// traced with one sample per pixel; this filter replaces supersampling.
//
// Temporal pass: the 3D point of pixel p of the centre frame (its depth) is projected
// straight into each neighbouring frame j by the warp equation (no chain of flows), and
// frame j's colour is read bilinearly at that sub-pixel position. Each of the four texels
// counts only when it shows the same surface: the same object id and a depth within
// `depth_tolerance` of the point's predicted depth there, widened by the local depth
// slope (background, +inf depth, matches background only; it moves by the rotation
// alone). The weights of the texels that pass are kept, so the weights renormalise over
// what is left. Walking outward from the centre, the first tap that finds nothing
// (another surface, the point behind the camera or outside the image, a missing frame)
// ends that side of the trajectory: a surface is never smeared across an occlusion. The
// centre pixel itself always counts, so every output is a convex combination of input
// colours. Mirror, glass and glossy pixels get a shorter temporal support: their
// reflections do not move with the flow of the surface. Spatial pass: a separable
// Gaussian on the temporally filtered image, renormalised at the image borders.
//
// Colour math is in float, projection in double. Each output pixel is computed on its own
// in a fixed tap order: the result is bit-identical for any thread count.
#include "engine/frame/frame.hpp"
#include "engine/frame/plane.hpp"
#include "engine/scene/scene.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace wt {

struct FilterOptions {
  enum class Variant {
    MotionCompensated,  // the method: temporal taps along the trajectory
    SpatialOnly,        // the spatial pass alone (the comparison "same spatial support")
    TimeAxis,           // temporal taps at the same pixel of each frame (no motion
                        // compensation, same surface test), then the spatial pass
  };
  Variant variant = Variant::MotionCompensated;
  int spatial_taps = 5;            // odd, 1..9 (the paper: 5)
  int temporal_taps = 9;           // odd, 1..9 (the paper: 9, frames i-4 .. i+4)
  float sigma_space = 0.65f;       // pixels (see engine/filter/README.md for the choice)
  float sigma_time = 2.0f;         // frames
  int specular_temporal_taps = 1;  // odd, on mirror and glass pixels
  int glossy_temporal_taps = 3;    // odd, on glossy pixels
  float depth_tolerance = 0.02f;   // relative, same-surface test of a temporal tap
  int threads = 2;                 // >= 1; the result does not depend on it
  // Object ids (index: id, non-zero: yes) whose pixels the tracer has antialiased
  // already: a pattern prefiltered over each sample's footprint on a diffuse surface,
  // whose shading is smooth. Their pixels pass through unfiltered wherever the 3x3
  // neighbourhood is the same object (silhouettes are filtered as everywhere). The
  // filter's bilinear temporal reads and its spatial Gaussian would only blur what the
  // prefilter resolved (antialiased_texture_objects).
  std::vector<std::uint8_t> antialiased_objects;
};

// Reusable buffers (one per caller; optional).
struct FilterWorkspace {
  Plane<V3f> temporal;
  Plane<V3f> horizontal;
};

// Filters window[centre]. window[k] is the frame centre + (k - centre) of the
// walkthrough, or null where it does not exist (the ends); taps beyond the span count as
// missing. Every frame needs its colour, depth and id planes at its camera's size, and
// the centre frame its material plane too. Throws wt::Error on a null centre, planes of
// the wrong size or invalid options.
Plane<V3f> filter_frame(std::span<const Frame* const> window, int centre,
                        const FilterOptions& options = {});
// The same into `out` (resized when it has another size).
void filter_frame(std::span<const Frame* const> window, int centre,
                  const FilterOptions& options, Plane<V3f>& out,
                  FilterWorkspace* workspace = nullptr);

// Throws wt::Error naming the option unless the options are valid.
void validate(const FilterOptions& options);

// Bytes the filter holds while filtering a width x height frame, the output included (the
// window's frames are the caller's).
std::size_t filter_working_set_bytes(int width, int height);

}  // namespace wt
