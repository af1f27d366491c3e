#pragma once
// One frame of the walkthrough: the planes the stages pass along (see ARCHITECTURE.md).
#include "engine/frame/plane.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

namespace wt {

class KeyframeReflections;

struct Frame {
  int index = 0;
  Camera camera;
  Plane<V3f> color;              // linear RGB radiance
  Plane<float> depth;            // camera-space z; +inf where no geometry
  Plane<std::uint32_t> id;       // object id, 0 = background
  Plane<std::uint8_t> material;  // MaterialClass of the visible surface
  Plane<V3f> normal;             // world-space shading normal (0 for background)
  Plane<std::uint8_t> traced;    // 1 where the pixel was ray traced
  // Keyframes only (empty otherwise): the colour a warp carries, computed once per
  // keyframe - colour / albedo where the warp re-textures, the colour elsewhere.
  Plane<V3f> shading;
  // Keyframes only (may be null): the shading of the diffuse points its mirror and glass
  // rays hit (engine/warp/keyframe_reflections.hpp), for its derived frames' such rays.
  std::shared_ptr<const KeyframeReflections> reflections;

  Frame() = default;
  Frame(int frame_index, const Camera& cam)
      : index(frame_index),
        camera(cam),
        color(cam.width, cam.height, V3f(0, 0, 0)),
        depth(cam.width, cam.height, std::numeric_limits<float>::infinity()),
        id(cam.width, cam.height, 0u),
        material(cam.width, cam.height, 0),
        normal(cam.width, cam.height, V3f(0, 0, 0)),
        traced(cam.width, cam.height, 0) {}
  int width() const { return camera.width; }
  int height() const { return camera.height; }
};

// Copies the planes a stage passes on (all but a keyframe's shading) into `to`, reusing
// its buffers when they have the size.
inline void copy_frame(const Frame& from, Frame& to) {
  to.index = from.index;
  to.camera = from.camera;
  to.color = from.color;
  to.depth = from.depth;
  to.id = from.id;
  to.material = from.material;
  to.normal = from.normal;
  to.traced = from.traced;
}

// The bytes of one width x height frame's planes (a keyframe's shading not included).
inline std::size_t frame_bytes(int width, int height) {
  const std::size_t n =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return n * (2 * sizeof(V3f) + sizeof(float) + sizeof(std::uint32_t) +
              2 * sizeof(std::uint8_t));
}

}  // namespace wt
