#pragma once
// The memory shape of a render (budgets/memory_plan.hpp) from its settings: which stages
// run, at what size, with which outputs. Shared by `render` (which enforces it) and
// `info` (which prints it).
#include "budgets/memory_plan.hpp"
#include "engine/filter/coverage_antialiasing.hpp"
#include "engine/scene/scene.hpp"
#include "engine/stream/frame_source.hpp"

#include <string>

namespace wt {

// The antialiasing of the output frames (README, "Antialiasing"): coverage (silhouettes
// from sub-pixel visibility, the default), the paper's motion-compensated Gaussian, or
// none. Reference frames are never filtered.
enum class Antialiasing { None, Coverage, Paper };
// "none", "coverage", "paper"; throws wt::UsageError naming --filter otherwise.
Antialiasing parse_antialiasing(const std::string& word);
const char* antialiasing_name(Antialiasing a);
CoverageDetection parse_coverage_detection(const std::string& word);
const char* coverage_detection_name(CoverageDetection d);
// What a mode's frames get: reference frames none, whatever was asked.
inline Antialiasing effective_antialiasing(Antialiasing a, RenderMode mode) {
  return mode == RenderMode::Reference ? Antialiasing::None : a;
}
// Frames needed on each side of a written one: the paper's 9 temporal taps need 4; the
// flow (EXR channels) needs 1; the coverage antialiasing and PNG, video or no output
// none (each frame is resolved on its own).
int run_halo(Antialiasing effective, bool flow);

struct RenderShapeInputs {
  RenderMode mode = RenderMode::Hybrid;
  int width = 0, height = 0;
  Antialiasing antialiasing = Antialiasing::Coverage;  // as asked (reference: none)
  int key_every = 25;
  bool exr = false, png = false, video = false;
  bool flow = false;  // the EXR frames carry the pixel flow (ExrChannels::All)
  const Scene* scene = nullptr;
  std::int64_t lighting_bytes = 0;  // what the tracer's lighting keeps (upper bound)
  std::int64_t lighting_setup_bytes = 0;  // its set-up peak, the kept part included
  std::int64_t texture_bytes = 0;         // the texture maps' cache and tables (0: none)
  bool stats = false;  // --stats: the segment analysis also estimates its outcome
};

RunShape render_shape(const RenderShapeInputs& in);
// The writers' own buffers per frame (EXR flow planes and colour conversion, PNG rows,
// the video frame).
std::int64_t writer_bytes(int width, int height, bool exr, bool flow, bool png,
                          bool video);
// The default budget of `render --memory`.
inline constexpr const char* kDefaultMemory = "1G";

}  // namespace wt
