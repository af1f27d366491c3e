// Where the error against the reference lives: for frames A-B of one or more modes'
// EXR frames (as `render` writes them) against the reference's, the AQM share of pixels
// above 1 JND (pursuit, the reference frame's velocities) broken down by what the
// reference pixel shows: a silhouette (another object in its 3x3 neighbourhood), the
// interior of a view-dependent object (mirror, glass, glossy), of a re-textured one (the
// tiles), of another diffuse one, or emitters and background.
//   error_breakdown --scene atrium --frames 0-49 REF_PATTERN TEST_PATTERN...
#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/texture/retexture.hpp"
#include "engine/util/error.hpp"
#include "io/exr_io.hpp"
#include "io/output_pattern.hpp"
#include "io/scene_source.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"
#include "tools/walkthrough/exr_velocity.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace wt;

enum Class { kSilhouette, kViewDependent, kRetextured, kDiffuse, kOther, kClasses };
const char* kNames[kClasses] = {"silhouette", "view-dependent", "re-textured", "diffuse",
                                "emitter/background"};

Plane<std::uint8_t> classify(const Plane<std::uint32_t>& id, const Scene& scene) {
  const int w = id.width(), h = id.height();
  Plane<std::uint8_t> c(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t own = id(x, y);
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < w && yy < h && id(xx, yy) != own) edge = true;
        }
      Class k = kOther;
      if (edge) {
        k = kSilhouette;
      } else if (own > 0 && own <= scene.objects.size()) {
        const Material& m = scene.materials[scene.objects[own - 1].material];
        if (is_view_dependent(m.kind))
          k = kViewDependent;
        else if (is_retextured(m))
          k = kRetextured;
        else if (m.kind == MaterialClass::Diffuse)
          k = kDiffuse;
      }
      c(x, y) = static_cast<std::uint8_t>(k);
    }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The share above 1 JND against the reference, by pixel class",
               "error_breakdown"};
  std::string scene_name = "atrium", frames = "0-49";
  double scale = 1;
  std::vector<std::string> patterns;
  app.add_option("--scene", scene_name, "the scene the frames show")
      ->capture_default_str();
  app.add_option("--scale", scale, "OBJ scale")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  app.add_option("--frames", frames, "A-B")->capture_default_str();
  app.add_option("patterns", patterns, "the reference pattern, then each test's")
      ->required()
      ->expected(2, 64);
  return run_tool(app, argc, argv, [&]() -> int {
    const FrameRange range = parse_frame_range(frames);
    const int first = range.first, last = range.last;
    ObjOptions obj;
    obj.scale = scale;
    const SceneSource src = load_scene(scene_name, obj, "");
    const OutputPattern ref(patterns[0]);
    std::vector<OutputPattern> tests;
    for (std::size_t i = 1; i < patterns.size(); ++i) tests.emplace_back(patterns[i]);
    // [test][class]: pixels in the class, pixels above 1 JND in it
    std::vector<std::array<double, kClasses>> in(tests.size()), above(tests.size());
    std::vector<double> total(tests.size(), 0.0);
    std::unique_ptr<AnimationQualityMetric> metric;
    double pixels = 0;
    for (int f = first; f <= last; ++f) {
      const ExrImage r = read_exr(ref.path(f));
      if (!r.id) throw Error("'" + ref.path(f) + "' has no id channel");
      const Plane<V2f> velocity = exr_velocity(r, "'" + ref.path(f) + "'");
      const Plane<std::uint8_t> cls = classify(*r.id, src.scene);
      if (!metric)
        metric =
            std::make_unique<AnimationQualityMetric>(r.color.width(), r.color.height());
      pixels += static_cast<double>(cls.size());
      for (std::size_t t = 0; t < tests.size(); ++t) {
        const AqmResult a =
            metric->compare(r.color, read_exr(tests[t].path(f)).color, velocity);
        for (std::size_t i = 0; i < cls.size(); ++i) {
          in[t][cls[i]] += 1;
          if (a.probability[i] >= 0.75f) {
            above[t][cls[i]] += 1;
            total[t] += 1;
          }
        }
      }
    }
    std::printf("%-28s %8s", "test", "all %");
    for (int k = 0; k < kClasses; ++k) std::printf("  %22s", kNames[k]);
    std::printf("\n%-28s %8s", "(class: % of pixels)", "");
    for (int k = 0; k < kClasses; ++k) std::printf("  %22.1f", 100 * in[0][k] / pixels);
    std::printf("\n");
    for (std::size_t t = 0; t < tests.size(); ++t) {
      std::printf("%-28s %8.2f", patterns[t + 1].substr(0, 28).c_str(),
                  100 * total[t] / pixels);
      // Each class: its share of the frame's pixels above 1 JND, and within the class.
      for (int k = 0; k < kClasses; ++k)
        std::printf("  %10.2f (%6.1f %%)", 100 * above[t][k] / pixels,
                    in[t][k] > 0 ? 100 * above[t][k] / in[t][k] : 0.0);
      std::printf("\n");
    }
    return 0;
  });
}
