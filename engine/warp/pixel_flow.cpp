#include "engine/warp/pixel_flow.hpp"

#include "engine/frame/image_velocity.hpp"
#include "engine/util/parallel.hpp"
#include "engine/warp/warp_equation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace wt {

namespace {

float inverse_depth(float z) {
  return z > 0.0f && z < std::numeric_limits<float>::infinity() ? 1.0f / z : 0.0f;
}

// The smaller in magnitude of the two one-sided differences of inverse depth at a pixel
// (along a stride), among neighbours that are not background.
float gradient(const float* depth, float own, bool has_lo, std::size_t lo, bool has_hi,
               std::size_t hi) {
  float g = 0;
  bool any = false;
  if (has_lo) {
    const float d = inverse_depth(depth[lo]);
    if (d > 0) {
      g = own - d;
      any = true;
    }
  }
  if (has_hi) {
    const float d = inverse_depth(depth[hi]);
    if (d > 0 && (!any || std::abs(d - own) < std::abs(g))) g = d - own;
  }
  return g;
}

bool visible(const Plane<float>& to_depth, double u2, double v2, float delta2,
             float relative) {
  const int w = to_depth.width();
  const int px = static_cast<int>(u2), py = static_cast<int>(v2);  // u2, v2 >= 0 here
  const std::size_t i = static_cast<std::size_t>(py) * static_cast<std::size_t>(w) +
                        static_cast<std::size_t>(px);
  const float* depth = to_depth.data();
  const float dt = inverse_depth(depth[i]);
  if (delta2 == 0.0f || dt == 0.0f) return delta2 == 0.0f && dt == 0.0f;
  const float tolerance = relative * delta2;
  // Close enough without any carry: the widened test below would accept it too.
  if (std::abs(delta2 - dt) <= tolerance) return true;
  const std::size_t sw = static_cast<std::size_t>(w);
  const float gx = gradient(depth, dt, px > 0, i - 1, px + 1 < w, i + 1);
  const float gy =
      gradient(depth, dt, py > 0, i - sw, py + 1 < to_depth.height(), i + sw);
  const float carry_x = gx * static_cast<float>(u2 - px - 0.5),
              carry_y = gy * static_cast<float>(v2 - py - 0.5);
  const float expected = dt + carry_x + carry_y;
  return std::abs(delta2 - expected) <= tolerance + std::abs(carry_x) + std::abs(carry_y);
}

}  // namespace

PixelFlow pixel_flow(const Camera& from, const Plane<float>& depth, const Camera& to,
                     const Plane<float>* to_depth, const FlowOptions& options) {
  PixelFlow flow;
  pixel_flow(from, depth, to, to_depth, flow, options);
  return flow;
}

void pixel_flow(const Camera& from, const Plane<float>& depth, const Camera& to,
                const Plane<float>* to_depth, PixelFlow& flow,
                const FlowOptions& options) {
  const int w = from.width, h = from.height;
  if (depth.width() != w || depth.height() != h)
    throw std::invalid_argument("pixel_flow: depth differs from the camera's size");
  if (to_depth && (to_depth->width() != to.width || to_depth->height() != to.height))
    throw std::invalid_argument(
        "pixel_flow: the other depth differs from its camera's size");
  const WarpEquation eq = warp_equation(from, to);
  if (flow.offset.width() != w || flow.offset.height() != h)
    flow.offset = Plane<V2f>(w, h);
  if (flow.valid.width() != w || flow.valid.height() != h)
    flow.valid = Plane<std::uint8_t>(w, h);
  std::vector<std::size_t> counts(static_cast<std::size_t>(h), 0);
  const double tw = to.width, th = to.height;
  parallel_for(h, std::max(1, options.threads), [&](int y) {
    std::size_t count = 0;
    const double v1 = y + 0.5;
    const double c0 = eq.h[0][1] * v1 + eq.h[0][2], c1 = eq.h[1][1] * v1 + eq.h[1][2],
                 c2 = eq.h[2][1] * v1 + eq.h[2][2];
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(x);
      const double u1 = x + 0.5;
      const double delta = disparity(depth[i]);
      const double qz = eq.h[2][0] * u1 + c2 + delta * eq.e[2];
      bool ok = qz > kMinQz;
      double u2 = 0, v2 = 0;
      if (ok) {
        const double iz = 1.0 / qz;
        u2 = (eq.h[0][0] * u1 + c0 + delta * eq.e[0]) * iz;
        v2 = (eq.h[1][0] * u1 + c1 + delta * eq.e[1]) * iz;
        ok = u2 >= 0 && u2 < tw && v2 >= 0 && v2 < th;
        if (ok && to_depth)
          ok = visible(*to_depth, u2, v2, static_cast<float>(delta * iz),
                       options.relative);
      }
      if (ok) {
        flow.offset[i] = V2f(static_cast<float>(u2 - u1), static_cast<float>(v2 - v1));
        flow.valid[i] = 1;
        ++count;
      } else {
        flow.offset[i] = V2f(0, 0);
        flow.valid[i] = 0;
      }
    }
    counts[static_cast<std::size_t>(y)] = count;
  });
  flow.valid_count = 0;
  for (std::size_t c : counts) flow.valid_count += c;
}

FrameFlow frame_flow(const Camera& camera, const Plane<float>& depth,
                     const Camera* previous, const Plane<float>* previous_depth,
                     const Camera* next, const Plane<float>* next_depth,
                     const FlowOptions& options) {
  auto none = [&] {
    PixelFlow f;
    f.offset = Plane<V2f>(camera.width, camera.height);
    f.valid = Plane<std::uint8_t>(camera.width, camera.height);
    return f;
  };
  FrameFlow ff;
  ff.forward = next ? pixel_flow(camera, depth, *next, next_depth, options) : none();
  ff.backward =
      previous ? pixel_flow(camera, depth, *previous, previous_depth, options) : none();
  return ff;
}

Plane<V2f> image_velocity(const FrameFlow& flow) {
  const PixelFlow& f = flow.forward;
  const PixelFlow& b = flow.backward;
  Plane<V2f> v(f.offset.width(), f.offset.height());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = image_velocity(f.offset[i], f.valid[i] != 0, b.offset[i], b.valid[i] != 0);
  return v;
}

}  // namespace wt
