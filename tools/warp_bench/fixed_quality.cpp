// Accuracy of the simplest hybrid along a walkthrough: every frame of --mode fixed
// against a ray trace of the same camera (one sample per pixel, the same shading), per
// frame: display-referred PSNR over all pixels and over the pixels that were warped (not
// traced), and the share of pixels that were holes.
//   fixed_quality --help
// --diffuse makes every material diffuse and the floor plain, as the warp's accuracy
// tests do: what remains is the error of the warp itself, not of reflections that do not
// move with the surfaces, nor of a 1-sample pattern's aliasing, which any resampling
// turns into a different pattern (the filter stage's job).
#include "engine/frame/display.hpp"
#include "engine/plan/key_spacing.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/trace/tracer.hpp"
#include "io/scene_source.hpp"
#include "tools/cli/option_values.hpp"
#include "tools/cli/tool_main.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace {
using namespace wt;

// PSNR of the sRGB-encoded display values on a 0..1 scale, over the pixels `use` admits.
template <class Use>
double psnr(const Frame& a, const Frame& b, Use&& use) {
  double se = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i) {
    if (!use(i)) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = srgb_encode(display_value(a.color[i][c], 1.0f)) -
                       srgb_encode(display_value(b.color[i][c], 1.0f));
      se += d * d;
    }
    n += 3;
  }
  if (n == 0) return 0;
  const double mse = se / static_cast<double>(n);
  return mse > 0 ? 10.0 * std::log10(1.0 / mse) : 99.0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  SceneArgs scene;
  std::string frames_text;
  int key_every = 25;
  bool diffuse = false;
  CLI::App app{"Every frame of --mode fixed against a trace of the same camera",
               "fixed_quality"};
  add_scene_options(app, scene);
  app.add_option("--key-every", key_every, "keyframe spacing")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--frames", frames_text, "frames A-B (default: all)");
  app.add_flag("--diffuse", diffuse,
               "every material diffuse and the floor plain (the warp's own error)");
  return run_tool(app, argc, argv, [&]() -> int {
    const ImageSize image = parse_size(scene.size);
    const int width = image.width, height = image.height;
    FrameRange range;
    if (!frames_text.empty()) range = parse_frame_range(frames_text);
    const int first = range.first;
    int last = range.last;
    ObjOptions obj;
    obj.scale = scene.scale;
    SceneSource src = load_scene(scene.scene, obj, "");
    if (diffuse)
      for (Material& m : src.scene.materials) {
        if (is_view_dependent(m.kind)) {
          m.kind = MaterialClass::Diffuse;
          m.diffuse = V3f(0.5f, 0.5f, 0.5f);
        }
        m.pattern = Pattern::None;
      }
    const Walkthrough walk(src.path, 0, 1);
    if (last < 0 || last >= walk.frame_count()) last = walk.frame_count() - 1;
    const Tracer tracer(src.scene, TraceOptions{});
    const KeySpacing spacing(walk.frame_count(), key_every);
    std::map<int, Frame> keys;
    auto key = [&](int f) -> const Frame& {
      auto it = keys.find(f);
      if (it != keys.end()) return it->second;
      Frame k(f, walk.camera(f, width, height));
      tracer.trace(k);
      return keys.emplace(f, std::move(k)).first->second;
    };
    std::printf(
        "scene %s%s, %dx%d, --key-every %d, frames %d-%d\nframe  psnr_all_db  "
        "psnr_warped_db  hole_share\n",
        src.scene.name.c_str(), diffuse ? " (all diffuse, plain floor)" : "", width,
        height, key_every, first, last);
    std::vector<double> all_db, warped_db, holes;
    for (int f = first; f <= last; ++f) {
      if (spacing.is_keyframe(f)) continue;
      const Segment seg = spacing.segment_of(f);
      for (auto it = keys.begin(); it != keys.end();)
        it = it->first < seg.a ? keys.erase(it) : std::next(it);
      DeriveStats ds;
      const Frame& ka = key(seg.a);
      const Frame& kb = key(seg.b);
      const Frame derived = derive_frame(f, walk.camera(f, width, height), ka, kb, tracer,
                                         DeriveOptions{}, &ds);
      Frame traced(f, walk.camera(f, width, height));
      tracer.trace(traced);
      const double pa = psnr(derived, traced, [](std::size_t) { return true; });
      const double pw =
          psnr(derived, traced, [&](std::size_t i) { return derived.traced[i] == 0; });
      const double h =
          static_cast<double>(ds.holes) / static_cast<double>(derived.color.size());
      all_db.push_back(pa);
      warped_db.push_back(pw);
      holes.push_back(h);
      std::printf("%5d  %11.2f  %14.2f  %10.5f\n", f, pa, pw, h);
    }
    double mean_holes = 0;
    for (double h : holes)
      mean_holes += h / static_cast<double>(std::max<std::size_t>(1, holes.size()));
    std::printf(
        "derived frames %zu: median PSNR all %.2f dB (min %.2f), warped pixels %.2f dB "
        "(min %.2f); holes mean %.4f %%, max %.4f %%\n",
        all_db.size(), median(all_db),
        all_db.empty() ? 0 : *std::min_element(all_db.begin(), all_db.end()),
        median(warped_db),
        warped_db.empty() ? 0 : *std::min_element(warped_db.begin(), warped_db.end()),
        100 * mean_holes,
        holes.empty() ? 0 : 100 * *std::max_element(holes.begin(), holes.end()));
    return 0;
  });
}
