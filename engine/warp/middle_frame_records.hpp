#pragma once
// The traced pixels of a segment's middle frame as shading records for the segment's
// other derived frames. A derived frame traces what neither keyframe saw (its holes: the
// aisle a pier uncovers, the image's edge the camera turns to); its neighbours in the
// segment trace nearly the same points again, each with a full set of shadow rays. The
// middle frame sees most of them (on the atrium 54-92 % of the points a segment's frames
// trace, warp_bench --middle-coverage), so it is derived first, its traced diffuse
// pixels kept as records (the shading over the albedo at a world point, as the
// keyframes' reflections keep theirs: engine/warp/keyframe_reflections.hpp), and every
// frame of the segment shades the hole points those records hold from them: a point
// within reach of at least two records that agree (a shadow's edge, where they do not,
// is traced), times the albedo over the pixel's own footprint.
//
// The records depend on the keyframes alone (the middle frame is derived from them), so
// that a range that starts inside a segment derives the same middle frame and renders
// the same frames as a whole run.
#include "engine/frame/frame.hpp"
#include "engine/scene/scene.hpp"
#include "engine/trace/shading_lookup.hpp"

#include <cstddef>

namespace wt {

// At most this share of a frame's pixels become records (a derived frame with more
// holes than that is split by the planner: PlacementOptions::split_hole_share).
inline constexpr double kMiddleRecordShare = 0.25;
std::size_t middle_frame_record_cap(int width, int height);
// The middle frame's re-traced mirrors and glass: the diffuse hits of their rays that it
// shaded (those its keyframes did not hold) serve the segment's other frames' mirror and
// glass rays as a keyframe's reflections do, at most as many as a keyframe keeps (one for
// every fourth pixel).
std::size_t middle_frame_reflection_cap(int width, int height);

// The records of frame's traced pixels (Frame::traced) on diffuse surfaces without an
// image map, in raster order, at most max_records: the point (the pixel centre's ray at
// its depth), its normal and object, the pixel's footprint there, its colour over the
// albedo the tracer gave it (patterns filtered over the pixel with prefilter_textures).
SecondaryHits middle_frame_records(const Frame& frame, const Scene& scene,
                                   bool prefilter_textures, std::size_t max_records);

// What the records of a width x height frame's middle frame hold at most, while they are
// made and while they serve: the two KeyframeReflections (of middle_frame_record_cap
// traced pixels and middle_frame_reflection_cap hits), the larger sort of the two, and
// while the middle frame is traced, a band of tiles' hits.
std::size_t middle_frame_records_bytes(int width, int height);

}  // namespace wt
