#include "tools/walkthrough/contact_sheet.hpp"

#include "tools/walkthrough/pixel_font.hpp"

#include <algorithm>
#include <cmath>

namespace wt {

V3f sheet_key_colour() { return V3f(1.0f, 0.45f, 0.05f); }
V3f sheet_background() { return V3f(0.02f, 0.02f, 0.02f); }

namespace {

// Weights of the source pixels that output pixel o of n covers when `size` pixels are
// squeezed into n: [o size / n, (o + 1) size / n) in source pixels.
struct Footprint {
  int first = 0;
  std::vector<float> weights;
};

std::vector<Footprint> footprints(int size, int n) {
  std::vector<Footprint> out(static_cast<std::size_t>(n));
  const double scale = static_cast<double>(size) / n;
  for (int o = 0; o < n; ++o) {
    const double a = o * scale, b = (o + 1) * scale;
    Footprint& f = out[static_cast<std::size_t>(o)];
    f.first = static_cast<int>(std::floor(a));
    for (int i = f.first; i < size && i < b; ++i) {
      const double w = std::min<double>(b, i + 1) - std::max<double>(a, i);
      f.weights.push_back(static_cast<float>(w / scale));
    }
  }
  return out;
}

}  // namespace

Plane<V3f> thumbnail(const Plane<V3f>& display, int width) {
  const int w = std::max(1, std::min(width, display.width()));
  const int h =
      std::max(1, static_cast<int>(std::lround(static_cast<double>(display.height()) * w /
                                               display.width())));
  const std::vector<Footprint> fx = footprints(display.width(), w),
                               fy = footprints(display.height(), h);
  // Rows first, then columns: each output pixel is its footprint's mean.
  Plane<V3f> rows(w, display.height(), V3f(0, 0, 0));
  for (int y = 0; y < display.height(); ++y)
    for (int x = 0; x < w; ++x) {
      const Footprint& f = fx[static_cast<std::size_t>(x)];
      V3f sum(0, 0, 0);
      for (std::size_t k = 0; k < f.weights.size(); ++k)
        sum += display(f.first + static_cast<int>(k), y) * f.weights[k];
      rows(x, y) = sum;
    }
  Plane<V3f> out(w, h, V3f(0, 0, 0));
  for (int y = 0; y < h; ++y) {
    const Footprint& f = fy[static_cast<std::size_t>(y)];
    for (int x = 0; x < w; ++x) {
      V3f sum(0, 0, 0);
      for (std::size_t k = 0; k < f.weights.size(); ++k)
        sum += rows(x, f.first + static_cast<int>(k)) * f.weights[k];
      out(x, y) = sum;
    }
  }
  return out;
}

Plane<V3f> contact_sheet(const std::vector<std::string>& header,
                         const std::vector<SheetThumbnail>& thumbnails,
                         const SheetLayout& layout) {
  int tw = 1, th = 1;
  for (const SheetThumbnail& t : thumbnails) {
    tw = std::max(tw, t.image.width());
    th = std::max(th, t.image.height());
  }
  const int n = static_cast<int>(thumbnails.size());
  const int columns = std::max(1, std::min(layout.columns, std::max(1, n)));
  const int rows = (n + columns - 1) / columns;
  const int m = layout.margin, scale = tw >= 150 ? 2 : 1, line = (kFontRows + 2) * scale;
  const int border = 2;  // a keyframe's frame, outside the thumbnail
  const int cell_w = tw + 2 * border, cell_h = th + 2 * border + line + scale;
  const int header_h = static_cast<int>(header.size()) * line;
  const int width = m + columns * (cell_w + m);
  const int height = m + header_h + (header.empty() ? 0 : m) + rows * (cell_h + m);
  Plane<V3f> sheet(width, height, sheet_background());
  for (std::size_t i = 0; i < header.size(); ++i)
    draw_text(sheet, header[i], m, m + static_cast<int>(i) * line, scale);
  const int top = m + header_h + (header.empty() ? 0 : m);
  for (int i = 0; i < n; ++i) {
    const SheetThumbnail& t = thumbnails[static_cast<std::size_t>(i)];
    const int x0 = m + (i % columns) * (cell_w + m),
              y0 = top + (i / columns) * (cell_h + m);
    if (t.key)
      for (int y = y0; y < y0 + t.image.height() + 2 * border; ++y)
        for (int x = x0; x < x0 + t.image.width() + 2 * border; ++x)
          sheet(x, y) = sheet_key_colour();
    for (int y = 0; y < t.image.height(); ++y)
      for (int x = 0; x < t.image.width(); ++x)
        sheet(x0 + border + x, y0 + border + y) = t.image(x, y);
    draw_text(sheet, t.caption, x0, y0 + t.image.height() + 2 * border + scale, scale,
              t.key ? sheet_key_colour() : V3f(0.85f, 0.85f, 0.85f));
  }
  return sheet;
}

}  // namespace wt
