#pragma once
// The forward 3D warp of a ray-traced keyframe into another camera (PLAN.md, "Warping"):
// every source pixel is carried by the warp equation, visited in the occlusion-compatible
// order, and splatted over its footprint: the pixel centres inside the image of the
// source pixel under the warp's local Jacobian (along the sample's own surface, whose
// slope comes from neighbours on that surface), clamped to max_splat pixels a side.
// Where splats overlap, a depth test at the pixel centre keeps the nearer surface, and on
// one surface the sample nearest the centre; its colour is then interpolated at the exact
// source point that lands on the centre. Beyond the clamp the rest of a footprint holds
// back farther surfaces without colour, so that a strongly magnified surface leaves holes
// for the tracer rather than gaps that show what lies behind it. Samples behind the
// destination, outside its view, or on a surface seen from its other side are dropped.
#include "engine/frame/frame.hpp"
#include "engine/frame/plane.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/scene.hpp"
#include "engine/warp/depth_test.hpp"
#include "engine/warp/warp_order.hpp"

#include <cstdint>
#include <functional>
#include <memory>

namespace wt {

enum class SplatSize : std::uint8_t {
  Adaptive = 0,  // the footprint from the warp's Jacobian on the sample's
                 // surface, 1..max_splat a side
  Fixed = 1,     // fixed_splat x fixed_splat pixels
};

struct WarpOptions {
  WarpOrder order = WarpOrder::OcclusionCompatible;
  SplatSize splat = SplatSize::Adaptive;
  int max_splat = 3;    // Adaptive: footprint side clamped to 1..max_splat (PLAN.md)
  int fixed_splat = 1;  // Fixed
  // Off: later writes win everywhere (the order alone resolves occlusion; for tests).
  bool depth_test = true;
  DepthTolerance tolerance;
  // The scene whose procedural patterns on diffuse surfaces are evaluated anew at each
  // destination pixel, over that pixel's own footprint, as the tracer evaluates them:
  // only the shading (colour / albedo) is warped there. A pattern near a pixel's size
  // cannot be resampled from another view (it comes out blurred, or as another moire),
  // while its value is a closed form of the point and the footprint. Null: colour warped
  // as it is.
  const Scene* textures = nullptr;
  bool prefilter_textures = true;  // as TraceOptions::prefilter_textures of the keyframes
  // False: re-textured pixels keep the warped shading (colour / albedo); the caller
  // applies the albedo once (apply_albedo), after blending two warps, instead of each
  // warp evaluating the pattern at every pixel.
  bool remodulate = true;
  // The albedo of image-textured surfaces (RetexturedObjects::image), which a G-buffer
  // cannot give: for the pixel centres of `camera` whose object in `id` has an image map
  // and whose `skip` (may be null) is 0, the albedo the tracer gives there (a primary
  // ray); other pixels are left as they are. Null: image-textured colour is warped as it
  // is. With remodulate, a warp carries their colour as it is too (no rays in a warp).
  std::function<void(const Camera& camera, const Plane<std::uint32_t>& id,
                     const Plane<std::uint8_t>* skip, Plane<V3f>& albedo)>
      image_albedo;
  int threads = 2;  // results are bit-identical for any count
};

// A keyframe seen from another camera. Where covered == 0 no sample landed (a hole).
struct WarpedImage {
  Camera camera;  // the destination
  Plane<V3f> color;
  // Destination camera z at the pixel centre; +inf: background or nothing. Where not
  // covered and finite: a surface the keyframe saw stretched past the splat's clamp
  // reaches the pixel without a sample (an occluder: nothing farther shows there).
  Plane<float> depth;
  Plane<float>
      depth_slope;  // |dz/du| + |dz/dv| of the sample's surface (depth per pixel)
  Plane<std::uint32_t> id;
  Plane<std::uint8_t> material;  // from the keyframe
  Plane<V3f> normal;             // world-space shading normal, from the keyframe
  Plane<float> confidence;       // 1 / footprint area, area >= 1 (0 where not covered)
  Plane<std::uint8_t> covered;
  std::size_t covered_count = 0;
};

// Scratch memory of the warp (about 80 bytes per pixel), kept between calls so
// that a stream of warps allocates nothing.
class WarpWorkspace {
 public:
  WarpWorkspace();
  ~WarpWorkspace();
  WarpWorkspace(const WarpWorkspace&) = delete;
  WarpWorkspace& operator=(const WarpWorkspace&) = delete;
  struct Buffers;
  std::unique_ptr<Buffers> buffers;
  // What a warp of a width x height keyframe into a width x height target holds; a
  // keyframe with its shading plane (warp_shading: every keyframe of a stream) spares
  // the workspace's own copy of it.
  static std::size_t bytes_for(int width, int height, bool keyframe_shading = false);
  // Frees the scratch; the next warp allocates it again (a caller that warps seldom
  // lends the bytes to other work in between: the segment analysis to its metric).
  void release();
  std::size_t allocated_bytes() const;  // what the scratch holds now
};
// A warped image's planes at width x height.
std::size_t warped_image_bytes(int width, int height);

// Two warps into one frame and the scratch they take turns with: what deriving a frame
// holds, and what a segment's analysis of its middle frame borrows (the source does one,
// then the other, so one set serves both).
struct WarpPair {
  WarpWorkspace scratch;
  WarpedImage from_a, from_b;
  static std::size_t bytes_for(int width, int height, bool keyframe_shading = false) {
    return WarpWorkspace::bytes_for(width, height, keyframe_shading) +
           2 * warped_image_bytes(width, height);
  }
};

// The colour a warp of `key` carries with these options: colour / albedo on re-textured
// surfaces (the albedo recomputed from the G-buffer, as the tracer gave it), the colour
// elsewhere. Computed once per keyframe into key.shading, every warp of it skips the
// work.
void warp_shading(const Frame& key, const WarpOptions& options, Plane<V3f>& shading);

// Multiplies the re-textured pixels of `color` (those whose id has a pattern, finite
// depth and mask 0; mask may be null) by the albedo the tracer gives the pixel of
// `camera` with that depth and normal: the second half of re-texturing when the warps
// leave it.
void apply_albedo(Plane<V3f>& color, const Camera& camera, const Plane<float>& depth,
                  const Plane<V3f>& normal, const Plane<std::uint32_t>& id,
                  const WarpOptions& options, const Plane<std::uint8_t>* mask = nullptr);

// key needs color, depth, id, material and normal planes of key.camera's size (and uses
// key.shading when it has that size and the options re-texture).
WarpedImage warp(const Frame& key, const Camera& target, const WarpOptions& options = {});
// The same into `out`, whose planes are reused when they have the target's size.
void warp(const Frame& key, const Camera& target, WarpedImage& out,
          const WarpOptions& options = {}, WarpWorkspace* workspace = nullptr);

}  // namespace wt
