#include "engine/filter/filter_quality.hpp"

#include "engine/frame/display.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

namespace {

V3f encoded(const V3f& c, float exposure) {
  return V3f(srgb_encode(display_value(c.x, exposure)),
             srgb_encode(display_value(c.y, exposure)),
             srgb_encode(display_value(c.z, exposure)));
}

bool used(const Plane<std::uint8_t>* mask, std::size_t i) {
  return !mask || (*mask)[i] != 0;
}

}  // namespace

double display_psnr(const Plane<V3f>& reference, const Plane<V3f>& test,
                    const Plane<std::uint8_t>* mask, float exposure) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (!used(mask, i)) continue;
    const V3f d = encoded(reference[i], exposure) - encoded(test[i], exposure);
    sum += static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y +
           static_cast<double>(d.z) * d.z;
    n += 3;
  }
  if (n == 0) return 0;
  if (sum == 0) return 99;
  return 10.0 * std::log10(static_cast<double>(n) / sum);
}

double flicker(const Plane<V3f>& a, const Plane<V3f>& b, const PixelFlow& flow,
               const Plane<std::uint8_t>* mask, float exposure) {
  const int w = a.width(), h = a.height(), bw = b.width(), bh = b.height();
  double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(x);
      if (!flow.valid[i] || !used(mask, i)) continue;
      const double sx = static_cast<double>(x) + flow.offset[i].x,
                   sy = static_cast<double>(y) + flow.offset[i].y;  // centre to centre
      const int x0 = static_cast<int>(std::floor(sx)),
                y0 = static_cast<int>(std::floor(sy));
      const float fx = static_cast<float>(sx - x0), fy = static_cast<float>(sy - y0);
      V3f v(0, 0, 0);
      float wsum = 0;
      for (int t = 0; t < 4; ++t) {
        const int tx = std::clamp(x0 + (t & 1), 0, bw - 1),
                  ty = std::clamp(y0 + (t >> 1), 0, bh - 1);
        const float wt = ((t & 1) ? fx : 1.0f - fx) * ((t >> 1) ? fy : 1.0f - fy);
        v += encoded(b(tx, ty), exposure) * wt;
        wsum += wt;
      }
      const V3f d = encoded(a[i], exposure) - v / wsum;
      sum += (std::abs(d.x) + std::abs(d.y) + std::abs(d.z)) / 3.0;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0;
}

double share_at_least(const Plane<float>& values, float threshold,
                      const Plane<std::uint8_t>* mask) {
  std::size_t hit = 0, n = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!used(mask, i)) continue;
    ++n;
    hit += values[i] >= threshold;
  }
  return n ? static_cast<double>(hit) / static_cast<double>(n) : 0;
}

}  // namespace wt
