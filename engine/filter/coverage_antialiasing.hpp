#pragma once
// Coverage antialiasing: silhouettes resolved from sub-pixel visibility, shading reused
// from the frame (issue 16; the default antialiasing since).
//
// Measured on the atrium against the reference, the error of a one-sample frame is at its
// silhouettes: a pixel that two surfaces share shows one of them whole. A spatial or
// temporal low-pass filter cannot fix that: the temporal taps stop at a change of
// surface, and the spatial Gaussian only blurs (small HDR highlights swell into blobs
// once the display clamps them). Sub-pixel visibility is cheap (primary rays in coherent
// packets: tens of millions a second), shading is not. So, per frame:
// 1. detection: primary rays through the four rook positions of the reference's
//    sub-pixel pattern; a pixel is a silhouette when one of them finds another surface
//    than its centre (another id, or a depth off the centre's surface by more than the
//    tolerance and the local slope) - which also finds features thinner than a pixel
//    that no pixel centre hits. The rooks are traced where a silhouette can be: next to
//    a pixel centre of another surface, where one probing rook (one ray a pixel) finds
//    another surface, and around every silhouette found, until no new one is found, so
//    that a thin feature is followed from wherever a centre or a probe met it
//    (CoverageDetection; every pixel's rooks, as the reference traces them, is a bench
//    row);
// 2. silhouette pixels get the other twelve positions (all sixteen of the reference's
//    pattern: where the reference refines a pixel, both see the same samples);
// 3. each sub-sample takes its surface's colour from the frame itself: bilinear among the
//    four pixel centres around it that show the same surface, else the nearest such pixel
//    of the 5 x 5 around; a sub-sample whose surface no pixel nearby shows (a thin
//    feature) is shaded by the tracer;
//    on mirrors and glass (with CoverageSampler::visible) "its surface" is the one its
//    specular chain ends on: the pixel centre's chain is traced, and each sub-sample's,
//    so that a reflected or refracted silhouette is found and resolved the same way;
// 4. the pixel is the mean of its sixteen sub-samples (a box filter over the pixel in
//    linear light, as the reference's). Every other pixel keeps its colour, unblurred.
// What it does not do: antialias detail inside a surface (the tracer prefilters patterns,
// on mirrors and glass over their ray differentials), nor the weaker branch of glass
// (its reflection).
//
// Deterministic: each pixel is resolved on its own, in a fixed order; the result does
// not depend on the thread count, nor on other frames (a range renders as a whole run).
#include "engine/frame/frame.hpp"
#include "engine/frame/plane.hpp"
#include "engine/frame/primary_hit.hpp"

#include <cstddef>
#include <functional>
#include <span>

namespace wt {

// What the resolve needs of a tracer (the stream wires the run's): primary hits and
// shaded radiance through image points of a camera (pixel units, a centre at x + 0.5),
// and the sub-pixel offsets to sample, the first four a rook pattern.
struct CoverageSampler {
  std::function<void(const Camera&, std::span<const V2d>, std::span<PrimaryHit>)>
      intersect;
  std::function<void(const Camera&, std::span<const V2d>, float spacing, std::span<V3f>)>
      shade;
  // The same hits followed through mirrors and glass to the surface each specular chain
  // ends on (Tracer::visible_surfaces). Given, a pixel of a mirror or glass (the frame's
  // material plane) is judged by what it shows there, so that edges seen in a mirror or
  // through a lens are resolved as the edges the camera sees directly; empty: such
  // pixels keep their colour unless the mirror's own outline crosses them.
  std::function<void(const Camera&, std::span<const V2d>, std::span<PrimaryHit>)> visible;
  std::span<const V2f> offsets;  // 4 to 16, in [0, 1)^2 from the pixel's corner
};

// Which pixels' rooks are traced to find the silhouettes.
enum class CoverageDetection {
  Rooks,   // every pixel's (as the reference does)
  Grow,    // those next to another surface's centre, and around every silhouette found
  Probes,  // as Grow, and one rook of every other pixel as a seed
};

struct CoverageOptions {
  CoverageDetection detection = CoverageDetection::Probes;
  int samples = 16;  // sub-samples of a silhouette pixel (4 .. the sampler's offsets)
  // A sub-sample on the centre's object lies on its surface when its depth is within this
  // share of the centre's, plus the surface's depth change over a pixel.
  float depth_tolerance = 0.02f;
  int threads = 2;  // of the resolve's own loops (the sampler's rays use the tracer's)
};

struct CoverageStats {
  std::size_t silhouette_pixels = 0;  // resolved from sub-samples
  std::size_t shaded_samples = 0;     // sub-samples no pixel nearby could colour
  std::size_t rays = 0;               // primary rays (detection and silhouettes)
  std::size_t candidates = 0;         // pixels whose rooks the detection traced
  std::size_t probes = 0;             // single-rook probes of the detection
};

// out: the antialiased colour of `frame` (resized to the frame's size). Needs the frame's
// colour, depth and id planes. Pixels where `skip` (may be null, else the frame's size)
// is non-zero keep their colour (holes of a warp that no one will see). Throws wt::Error
// on planes of the wrong size, a sampler without offsets, or invalid options.
void coverage_antialias(const Frame& frame, const CoverageSampler& sampler,
                        const CoverageOptions& options, Plane<V3f>& out,
                        CoverageStats* stats = nullptr,
                        const Plane<std::uint8_t>* skip = nullptr);

// The same resolve of several colour planes that share the frame's geometry (its
// camera, depth and id: the segment analysis's two warps of its middle frame): the rays
// are traced once, each plane is resolved into its output (as many as inputs, none of
// them an input).
void coverage_antialias(const Frame& frame, std::span<const Plane<V3f>* const> colors,
                        const CoverageSampler& sampler, const CoverageOptions& options,
                        std::span<Plane<V3f>* const> outputs,
                        CoverageStats* stats = nullptr,
                        const Plane<std::uint8_t>* skip = nullptr);

// Bytes the resolve of a width x height frame holds besides the frame and the outputs:
// its per-band buffers, for `colors` colour planes resolved at once, and what the
// mirror and glass pixels' centres show at the ends of their chains.
std::size_t coverage_working_set_bytes(int width, int height, int colors = 1);

}  // namespace wt
