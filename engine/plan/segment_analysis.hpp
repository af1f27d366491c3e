#pragma once
// The analysis of one segment [a, b] of the walkthrough (PLAN.md, "Segment recursion",
// steps 2-6; the paper, section 3.2): warp both keyframes into the middle frame m,
// compare the two warps with the AQM at m's velocities, select the view-dependent objects
// to re-trace, mask them and the holes, and decide whether to split the segment at m.
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/frame/frame.hpp"
#include "engine/plan/key_spacing.hpp"
#include "engine/warp/forward_warp.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace wt {

struct PlacementOptions {
  int key_every = 25;
  double split_share = 0.10;  // split when more of the unmasked pixels are above 1 JND
  // ... or when neither warp explains more than this share of m's pixels (holes, and
  // pixels one warp shows but the other's footprint hides: a wall the camera nears, the
  // inside of a solid): their derived frames would be mostly traced, and what the
  // keyframes did not see cannot pass as agreement.
  double split_hole_share = 0.25;
  double object_share = 0.25;  // re-trace an object with more of its pixels above 1 JND
  int min_group = 16;          // ... or an 8-connected group this large above 2 JND
  // ... or more of its pixels masked from the metric (holes and their margin) than this
  // share: the metric cannot judge what the warps show of it, and it stands between
  // traced pixels that show the highlight where m's eye sees it (a glossy torus the
  // camera nears: the keyframes' pixels splatted apart, the holes between them traced).
  double unjudged_share = 0.5;
  // Holes are masked with a margin: the metric's band filters spread a hole's edge over
  // several pixels, and what a hole shows is traced anyway.
  int hole_margin = 4;
  // How the two keyframes are warped into the middle frame: as the derived frames will
  // be (retexturing_warp of the run's tracer).
  WarpOptions warp;
  // The antialiasing the derived frames will get (the run's; empty: none), applied to
  // both warps before they are compared, so that the metric judges what the viewer will
  // see: the warps of a silhouette alias differently at one sample per pixel, while
  // the antialiased frames resolve it from sub-pixel visibility. Each of `colors` (the
  // two warps, over m's geometry in `frame`) is resolved into its `out`; pixels where
  // `skip` is set (holes) keep their colour.
  std::function<void(const Frame& frame, std::span<const Plane<V3f>* const> colors,
                     const Plane<std::uint8_t>& skip, std::span<Plane<V3f>* const> out)>
      antialias;
  // The highlight a glossy surface shows toward an eye point, from the run's lights with
  // no shadows (Tracer::unshadowed_highlights; empty: not predicted). Both warps carry
  // their keyframes' highlights, which stand where those keyframes saw them: at m a
  // moving highlight is two faded copies in the derived frames while both warps can
  // agree with each other. Where it is given, the glossy pixels of the comparison are
  // the blend's highlight against m's own (predicted), so that the metric sees it.
  // Toward each of `eyes` into `highlights` (as many): both keyframes' eyes and m's.
  std::function<void(std::uint32_t id, const V3f& position, const V3f& normal,
                     std::span<const V3f> eyes, std::span<V3f> highlights)>
      highlight;
  int threads = 2;  // the highlights' prediction, rows in parallel (0: every core)
  // Also estimate the derived frames' share above 1 JND (a second run of the metric;
  // SegmentAnalysis::expected_share_above_1jnd): the run's --stats and the bench report
  // it beside the outcome. The decisions do not depend on it.
  bool expected_share = false;
};

struct SegmentAnalysis {
  Segment segment;
  bool split = false;
  bool camera_at_rest = false;     // a, m and b share one camera: no warp, no metric
  bool specular_analysis = false;  // view-dependent pixels were in view at m
  double share_above_1jnd = 0;     // of the pixels neither masked as hole nor object
  double share_above_1jnd_unmasked = 0;  // of all pixels, before masking
  // The planner's estimate of the derived frames' share above 1 JND against the truth,
  // of all pixels (holes and re-traced objects counted as the trace's): the metric
  // between the blend-to-be (the warps mixed as the blend mixes them, the blend's
  // highlight on glossy surfaces) and the second warp (m's own highlight), over the
  // pixels the first comparison counts. -1: not estimated
  // (PlacementOptions::expected_share off, or the camera at rest).
  double expected_share_above_1jnd = -1;
  double max_probability = 0;
  double hole_share = 0;                       // pixels neither warp covers at m
  std::vector<std::uint32_t> retrace_objects;  // sorted ids
  double warp_seconds = 0, aqm_seconds = 0;
};

// key_a and key_b are the traced keyframes of `segment`; camera_m is frame m's camera,
// camera_before / camera_after those of m - 1 and m + 1 (null beyond the walkthrough).
// warps (may be null: a pair of its own) is the scratch of the two warps of m; its
// planes are used up after (the colours and normals hold the analysis's images).
SegmentAnalysis analyse_segment(const Segment& segment, const Frame& key_a,
                                const Frame& key_b, const Camera& camera_m,
                                const Camera* camera_before, const Camera* camera_after,
                                AnimationQualityMetric& metric,
                                const PlacementOptions& options,
                                WarpPair* warps = nullptr);

// What analyse_segment holds besides the keyframes, the metric's own working set and the
// two warps (its `warps`, the derive workspace's in a run): the middle frame's planes,
// the two colours (three with PlacementOptions::expected_share) and their antialiasing.
std::size_t analysis_working_set_bytes(int width, int height,
                                       bool expected_share = false);
// What a run's analyses hold besides its derive workspace (whose two warps they borrow,
// and whose warps' scratch they free while they compare): the metric's bank and tables
// for the whole run; while one runs, its own planes and the metric's scratch and
// results, less the bytes the warps' scratch gave back; between them, while a segment
// is derived, its middle frame's records (engine/warp/middle_frame_records.hpp).
std::size_t analysis_beyond_derive_bytes(int width, int height, int metric_threads,
                                         bool expected_share = false);

// The ids of view-dependent objects to re-trace from a probability map at m and m's item
// buffer: an 8-connected group of at least min_group of the object's pixels with
// P >= 0.9375 (2 JND), or more than object_share of its pixels with P >= 0.75 (1 JND)
// (of those not masked by `ignore`), or more than unjudged_share of all its pixels
// masked.
std::vector<std::uint32_t> select_objects(const Plane<float>& probability,
                                          const Plane<std::uint32_t>& id,
                                          const Plane<std::uint8_t>& material,
                                          const Plane<std::uint8_t>& ignore,
                                          const PlacementOptions& options);

}  // namespace wt
