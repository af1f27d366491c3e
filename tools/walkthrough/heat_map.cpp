#include "tools/walkthrough/heat_map.hpp"

#include <algorithm>
#include <array>

#include "engine/frame/display.hpp"
#include "tools/walkthrough/pixel_font.hpp"

namespace wt {
namespace {

int legend_scale(int width) { return width >= 400 ? 2 : 1; }

}  // namespace

V3f heat_colour(float p) {
  static constexpr std::array<std::array<float, 3>, 5> ramp = {
      {{0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}};
  const float t = std::clamp(p, 0.0f, 1.0f) * 4.0f;
  const auto k = static_cast<std::size_t>(std::min(t, 3.0f));
  const float f = t - static_cast<float>(k);
  V3f c;
  for (int ch = 0; ch < 3; ++ch)
    c[ch] = ramp[k][static_cast<std::size_t>(ch)] * (1 - f) +
            ramp[k + 1][static_cast<std::size_t>(ch)] * f;
  return c;
}

int heat_map_legend_rows(int width) {
  // gap, bar, tick, gap, text, gap
  const int s = legend_scale(width);
  return s * (2 + 6 + 2 + 1 + 5 + 2);
}

Plane<V3f> heat_map(const Plane<V3f>& reference, const Plane<float>& p, float exposure) {
  const int w = p.width(), h = p.height(), s = legend_scale(w);
  Plane<V3f> out(w, h + heat_map_legend_rows(w), V3f(0, 0, 0));
  // The map: the reference's grey as displayed, the false colour mixed in by P so that
  // invisible differences leave the image as it is.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const V3f& c = reference(x, y);
      const float grey = 0.2126f * display_value(c.x, exposure) +
                         0.7152f * display_value(c.y, exposure) +
                         0.0722f * display_value(c.z, exposure);
      const float a = std::clamp(p(x, y), 0.0f, 1.0f);
      out(x, y) = V3f(0.6f * grey) * (1.0f - a) + heat_colour(a) * a;
    }
  // The bar: P rises linearly from 0 at the left to 1 at the right, drawn as the map
  // draws it over black.
  const int bar_top = h + 2 * s, bar_rows = 6 * s, tick_rows = 2 * s;
  auto column_of = [w](double prob) {
    return std::clamp(static_cast<int>(prob * (w - 1) + 0.5), 0, w - 1);
  };
  for (int x = 0; x < w; ++x) {
    const float prob = w > 1 ? static_cast<float>(x) / static_cast<float>(w - 1) : 1.0f;
    for (int y = bar_top; y < bar_top + bar_rows; ++y)
      out(x, y) = heat_colour(prob) * prob;
  }
  struct Mark {
    double p;
    const char* label;
  };
  const int text_top = bar_top + bar_rows + tick_rows + s;
  for (const Mark m : {Mark{0, "0"}, Mark{0.5, ".5"}, Mark{0.75, ".75"},
                       Mark{0.95, ".95"}, Mark{1, "1"}}) {
    const int x = column_of(m.p);
    for (int y = bar_top; y < bar_top + bar_rows + tick_rows; ++y)
      for (int dx = 0; dx < s; ++dx)
        if (x + dx < w) out(x + dx, y) = V3f(1, 1, 1);
    // Labels sit centred on their tick, but "0" starts at the left edge, "1" ends at the
    // right one and ".95" ends at its tick (it would run into "1").
    const int tw = text_width(m.label, s);
    int left = x - tw / 2;
    if (m.p == 0) left = 0;
    if (m.p == 1) left = w - tw;
    if (m.p == 0.95) left = x - tw - s;
    draw_text(out, m.label, left, text_top, s);
  }
  return out;
}

}  // namespace wt
