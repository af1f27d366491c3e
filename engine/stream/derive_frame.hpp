#pragma once
// An in-between frame from its two keyframes (PLAN.md, step 7, and "Compositing"): warp
// both keyframes into the frame's camera, blend them, and ray trace only the holes (and
// any pixels the caller asks for) with the tracer's masked entry point. Always from the
// fully traced keyframes, never from a derived frame.
#include "engine/frame/frame.hpp"
#include "engine/stream/visibility_probe.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/warp/blend.hpp"
#include "engine/warp/forward_warp.hpp"
#include "engine/warp/keyframe_reflections.hpp"
#include "engine/warp/keyframe_shading.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wt {

struct DeriveOptions {
  // The warps also re-evaluate the tracer's patterns at each pixel (retexturing_warp), so
  // that a derived texture is what the tracer gives.
  WarpOptions warp;
  BlendOptions blend;
  // Objects (ids, sorted) whose pixels are ray traced wherever the blend shows them: the
  // view-dependent objects the metric selected for the segment (PLAN.md, step 4).
  std::vector<std::uint32_t> retrace_objects;
  // Sparse primary rays that find surfaces neither keyframe saw in front (a thin wall,
  // the inside of a solid): the pixels around them are traced.
  VisibilityProbeOptions probe;
  // Pixels where the blended frame shows two objects side by side (another object among
  // the 8 neighbours; the background does not count) are traced: the warp's error
  // gathers there. Which object a warped edge pixel shows, and with what shading, the
  // splats and the blend's depth test decide, and at an edge without a depth jump (the
  // floor meeting a wall, a frame on its wall) they take another surface or another
  // sample of it than the trace; the coverage antialiasing then resolves the edge from
  // the frame's own centres. False: warped (the bench's row `hybrid-edges-warped`).
  bool trace_edges = true;
  // Diffuse points that the traced pixels' mirror and glass rays hit take their shading
  // from the keyframes that saw them (engine/warp/keyframe_shading.hpp); false: every
  // hit is shaded (the bench's row `hybrid-shaded`).
  bool keyframe_shading = true;
  // With keyframe_shading: the traced diffuse pixels (edges, holes) take their shading
  // from the keyframes' pixels that show their point, as the warp's pixels do, before
  // the middle frame's records (KeyframeShadingOptions::primary_from_keyframes); false:
  // from the middle frame's records, else shaded (the bench's row
  // `hybrid-traced-shaded`).
  bool traced_from_keyframes = true;
  // The records of the segment's middle frame's traced pixels (may be null;
  // engine/warp/middle_frame_records.hpp): the holes and re-traced diffuse hits they hold
  // are shaded from them. With keyframe_shading only.
  const KeyframeReflections* middle = nullptr;
  // The diffuse hits that the middle frame's re-traced mirror and glass rays shaded (the
  // ones its keyframes did not hold; may be null): they serve the secondary hits of the
  // segment's other frames.
  const KeyframeReflections* middle_reflections = nullptr;
  // Where the diffuse hits that the traced pixels' mirror and glass rays shaded go (may
  // be null; the first max_secondary_hits): the middle frame's, for middle_reflections.
  SecondaryHits* secondary_hits = nullptr;
  std::size_t max_secondary_hits = 0;
};

struct DeriveStats {
  std::size_t holes = 0;    // pixels neither keyframe supplied
  std::size_t objects = 0;  // pixels of re-traced objects (not holes)
  std::size_t unseen = 0;   // pixels traced because a probe found another surface
  std::size_t edges = 0;    // pixels traced as edges between objects (none of the above)
  std::size_t traced = 0;   // pixels ray traced (holes, re-traced objects, edges, unseen)
  std::size_t probes = 0, failed_probes = 0;
  // Traced pixels shaded from the keyframes' pixels, and from the middle frame's records.
  std::size_t from_keyframes = 0, from_middle = 0;
  // Diffuse hits of the traced pixels' mirror and glass rays, those of them whose
  // shading a keyframe (or the middle frame) held, and of those, the ones the keyframes'
  // reflections held and the ones the middle frame held.
  std::uint64_t secondary_hits = 0, secondary_hits_from_keyframes = 0,
                secondary_hits_from_reflections = 0, secondary_hits_from_middle = 0;
  double warp_seconds = 0, blend_seconds = 0, trace_seconds = 0;
};

// The two warps and their scratch, kept between calls (a stream of derived frames then
// allocates nothing but the hole mask).
struct DeriveWorkspace {
  WarpPair warps;  // lent to the segment analysis between frames (FrameSource)
  VisibilityProbeWorkspace probe;
};

// `base` with the tracer's scene as the warp's textures, filtered as the tracer filters
// them.
WarpOptions retexturing_warp(const Tracer& tracer, WarpOptions base = {});

// Marks in mask the pixels of an object (id > 0) with another object among their 8
// neighbours (the background, id 0, does not count) that mask did not hold; returns how
// many (DeriveOptions::trace_edges).
std::size_t mark_object_edges(const Plane<std::uint32_t>& id, Plane<std::uint8_t>& mask);

// What deriving a width x height frame holds besides the frame and its keyframes: the
// workspace (two warps and the warp's scratch, the visibility probes) and the blend's
// mask, for keyframes that carry their shading plane (as the keyframe stage's do).
std::size_t derive_working_set_bytes(
    int width, int height, int probe_spacing = VisibilityProbeOptions{}.spacing);

// Fills `frame` (its index and camera set, its planes of the camera's size, as Frame's
// constructor makes them) from keyframes key_a and key_b; their indices give the time
// weights (equal indices weigh both alike). Afterwards frame.traced is 1 exactly where
// pixels were ray traced (holes, the pixels of options.retrace_objects and those
// around failed visibility probes); colour and
// G-buffer come from the trace there and from the blend elsewhere.
void derive_frame(const Frame& key_a, const Frame& key_b, const Tracer& tracer,
                  Frame& frame, const DeriveOptions& options = {},
                  DeriveStats* stats = nullptr, DeriveWorkspace* workspace = nullptr);

// The same into a new frame `index` with `camera`.
Frame derive_frame(int index, const Camera& camera, const Frame& key_a,
                   const Frame& key_b, const Tracer& tracer,
                   const DeriveOptions& options = {}, DeriveStats* stats = nullptr,
                   DeriveWorkspace* workspace = nullptr);

}  // namespace wt
