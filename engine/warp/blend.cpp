#include "engine/warp/blend.hpp"

#include "engine/util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wt {

namespace {
float inverse(float z) {
  return z > 0.0f && z < std::numeric_limits<float>::infinity() ? 1.0f / z : 0.0f;
}
}  // namespace

namespace {
// Whether pixel i, covered by `covered` only, lies behind a surface whose footprint
// reaches it in `uncovered`.
bool hidden_by_footprint(const WarpedImage& uncovered, const WarpedImage& covered,
                         std::size_t i, const DepthTolerance& tolerance) {
  const float occluder = inverse(uncovered.depth[i]);
  if (occluder == 0.0f) return false;
  const float shown = inverse(covered.depth[i]);
  if (occluder <= shown) return false;
  const float so = uncovered.depth_slope[i] * occluder * occluder,
              ss = covered.depth_slope[i] * shown * shown;
  return !same_surface_inverse(occluder, so, shown, ss, tolerance);
}
}  // namespace

bool shown_by_neither(const WarpedImage& a, const WarpedImage& b, std::size_t i,
                      const DepthTolerance& tolerance) {
  const bool ca = a.covered[i] != 0, cb = b.covered[i] != 0;
  if (ca == cb) return !ca;
  return ca ? hidden_by_footprint(b, a, i, tolerance)
            : hidden_by_footprint(a, b, i, tolerance);
}

BlendPick blend_pick(const WarpedImage& a, const WarpedImage& b, std::size_t i,
                     float time_a, float time_b, const DepthTolerance& tolerance) {
  const bool ca = a.covered[i] != 0, cb = b.covered[i] != 0;
  if (!(ca && cb)) return {false, ca ? 1.0f : 0.0f, ca ? &a : &b};
  // Compared in inverse depth, where the slope term is (dz per pixel) / z^2.
  const float da = inverse(a.depth[i]), db = inverse(b.depth[i]);
  const float sa = a.depth_slope[i] * da * da, sb = b.depth_slope[i] * db * db;
  if (same_surface_inverse(da, sa, db, sb, tolerance)) {
    const float wa = a.confidence[i] * time_a, wb = b.confidence[i] * time_b;
    const float sum = wa + wb;
    const float ka = sum > 0.0f ? wa / sum : 0.5f;
    return {true, ka, ka >= 1.0f - ka ? &a : &b};
  }
  return da >= db ? BlendPick{false, 1.0f, &a}
                  : BlendPick{false, 0.0f, &b};  // the nearer surface
}

Plane<std::uint8_t> blend(const WarpedImage& a, const WarpedImage& b, double time,
                          Frame& out, const BlendOptions& options) {
  const int w = a.color.width(), h = a.color.height();
  if (b.color.width() != w || b.color.height() != h || out.color.width() != w ||
      out.color.height() != h)
    throw std::invalid_argument("blend: the warps and the frame differ in size");
  Plane<std::uint8_t> hole(w, h, 0);
  const float t = static_cast<float>(std::clamp(time, 0.0, 1.0));
  // Closeness in time; a keyframe at the frame itself takes all the weight.
  const float time_a = 1.0f - t, time_b = t;
  parallel_for(h, std::max(1, options.threads), [&](int y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    for (std::size_t i = row; i < row + static_cast<std::size_t>(w); ++i) {
      if (shown_by_neither(a, b, i, options.tolerance)) {
        hole[i] = 1;
        out.color[i] = V3f(0, 0, 0);
        out.depth[i] = std::numeric_limits<float>::infinity();
        out.id[i] = 0;
        out.material[i] = 0;
        out.normal[i] = V3f(0, 0, 0);
        continue;
      }
      const BlendPick k = blend_pick(a, b, i, time_a, time_b, options.tolerance);
      const WarpedImage* pick = k.pick;
      out.color[i] = k.mixed ? a.color[i] * k.weight_a + b.color[i] * (1.0f - k.weight_a)
                             : pick->color[i];
      out.depth[i] = pick->depth[i];
      out.id[i] = pick->id[i];
      out.material[i] = pick->material[i];
      out.normal[i] = pick->normal[i];
    }
  });
  return hole;
}

}  // namespace wt
