#pragma once
// Pixel flow (PLAN.md, "Pixel flow"; INTERFACE.md, flow channels): for each pixel of a
// frame, where its 3D point appears in another camera, by the warp equation in double.
// The offset is a displacement in pixels, target minus source, x right and y down, pixel
// centres at (x + 0.5, y + 0.5). Background pixels (+inf depth) move by the rotation
// alone. A pixel is valid when its point lies in front of the other camera, inside its
// image and, given the other frame's depth, is visible there; elsewhere the offset is 0.
//
// Visibility: the other frame's inverse depth at the pixel containing the point, carried
// to the point's sub-pixel position along the local inverse-depth plane (its gradient
// from the smaller one-sided difference per axis, so that an edge next door does not tilt
// it), must match the point's own within `relative` of it plus the size of that carry
// (the gradient is only a guess at creases and silhouettes, so any carry between none and
// twice the estimate is accepted). A slanted floor thus stays valid at grazing angles,
// while an occluder in front (or a surface the other frame does not show) fails.
// Background matches only background.
#include "engine/frame/plane.hpp"
#include "engine/scene/camera.hpp"
#include "engine/util/vector.hpp"

#include <cstdint>

namespace wt {

struct PixelFlow {
  Plane<V2f> offset;
  Plane<std::uint8_t> valid;
  std::size_t valid_count = 0;
};

struct FlowOptions {
  float relative = 0.01f;  // of the inverse depth (= of the depth, to first order)
  int threads = 2;         // results are bit-identical for any count
};

// to_depth: the other frame's depth plane (to's size) for the visibility test, or null
// for none (in front and inside the image only).
PixelFlow pixel_flow(const Camera& from, const Plane<float>& depth, const Camera& to,
                     const Plane<float>* to_depth, const FlowOptions& options = {});
// The same into `flow`, whose planes are reused when they have from's size.
void pixel_flow(const Camera& from, const Plane<float>& depth, const Camera& to,
                const Plane<float>* to_depth, PixelFlow& flow,
                const FlowOptions& options = {});

// A frame's flow to its neighbours, as the EXR channels forward.* and backward.* carry
// it.
struct FrameFlow {
  PixelFlow forward;   // to the next frame
  PixelFlow backward;  // to the previous frame
};

// previous / next may be null (the ends of the walkthrough): that flow is all invalid.
// Their depths may be null as in pixel_flow.
FrameFlow frame_flow(const Camera& camera, const Plane<float>& depth,
                     const Camera* previous, const Plane<float>* previous_depth,
                     const Camera* next, const Plane<float>* next_depth,
                     const FlowOptions& options = {});

// Image velocity in pixels per frame of every pixel (engine/frame/image_velocity.hpp).
Plane<V2f> image_velocity(const FrameFlow& flow);

}  // namespace wt
