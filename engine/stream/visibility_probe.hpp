#pragma once
// Probes a derived frame for surfaces that no keyframe saw in front (issue 17): a thin
// wall the camera is about to pass through, the inside of a solid the camera is in, any
// occluder between the keyframes' views. A warp cannot show what neither keyframe saw,
// and its depth test only chooses among what they saw, so the frame may show the room
// behind a wall while the trace of the same camera sees the wall.
//
// Primary rays (visibility only, no shading) through a sparse grid of pixel centres. A
// probe fails when its pixel shows another object than it hit, or the same object at a
// depth the surface's slope does not allow. One whose hit a pixel of its 3 x 3 shows is
// left alone (a silhouette the warp put a pixel off: on the atrium, tracing around
// those traced 3 % more pixels for the same error against the reference); one whose hit
// no pixel nearby shows marks the pixels out to the next probes (a surface the frame
// does not show). When most probes fail (the camera inside or right behind geometry) the
// whole frame is marked.
#include "engine/frame/frame.hpp"
#include "engine/frame/plane.hpp"
#include "engine/frame/primary_hit.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace wt {

using PrimaryIntersector =
    std::function<void(const Camera&, std::span<const V2d>, std::span<PrimaryHit>)>;

struct VisibilityProbeOptions {
  int spacing = 4;  // pixels between probes (0: no probes)
  // A probe agrees with a pixel on its object when its depth is within this share of
  // the pixel's, plus the surface's depth change over the probe's reach.
  float depth_tolerance = 0.02f;
  // Above this share of failed probes the whole frame is marked.
  float whole_frame_share = 0.5f;
};

struct VisibilityProbeStats {
  std::size_t probes = 0, failed = 0;
  std::size_t unseen = 0;  // failed probes whose hit no pixel nearby shows
  std::size_t marked = 0;  // pixels newly marked in the mask
};

// Reusable buffers of the probes.
struct VisibilityProbeWorkspace {
  std::vector<V2d> points;
  std::vector<PrimaryHit> hits;
  std::vector<std::uint8_t> failed;  // per probe
};

// Marks in `mask` (the frame's size; 1 = to be traced) the pixels around failed probes
// of `frame` (its depth and id planes). Pixels already marked stay marked.
void probe_visibility(const Frame& frame, const PrimaryIntersector& intersect,
                      const VisibilityProbeOptions& options, Plane<std::uint8_t>& mask,
                      VisibilityProbeStats* stats = nullptr,
                      VisibilityProbeWorkspace* workspace = nullptr);

// The workspace's bytes for a width x height frame.
std::size_t visibility_probe_bytes(int width, int height, int spacing);

}  // namespace wt
