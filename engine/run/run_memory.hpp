#pragma once
// The memory shape of a render (budgets/memory_plan.hpp) from its settings: which stages
// run, at what size, with which outputs. Shared by `render` (which enforces it) and
// `info` (which prints it).
#include "budgets/memory_plan.hpp"
#include "engine/scene/scene.hpp"
#include "engine/stream/frame_source.hpp"

namespace wt {

struct RenderShapeInputs {
  RenderMode mode = RenderMode::Hybrid;
  int width = 0, height = 0;
  bool filtering = true;
  int halo = 4;
  int key_every = 25;
  bool exr = false, png = false, video = false;
  const Scene* scene = nullptr;
  std::int64_t lighting_bytes = 0;  // known once the tracer is built; 0 before
};

RunShape render_shape(const RenderShapeInputs& in);
// The writers' own buffers per frame (EXR flow planes and colour conversion, PNG rows,
// the video frame).
std::int64_t writer_bytes(int width, int height, bool exr, bool png, bool video);
// The default budget of `render --memory`.
inline constexpr const char* kDefaultMemory = "1G";

}  // namespace wt
