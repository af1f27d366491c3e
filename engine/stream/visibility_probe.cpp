#include "engine/stream/visibility_probe.hpp"

#include "engine/frame/surface_match.hpp"
#include "engine/util/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wt {

namespace {
// Whether pixel (x, y) of the frame shows the probe's hit, within two pixels' slope.
bool shows(const Frame& f, int x, int y, const PrimaryHit& hit, float tolerance) {
  return on_surface(f.id(x, y), f.depth(x, y), surface_slope(f, x, y), hit, tolerance,
                    2.0f);
}
}  // namespace

std::size_t visibility_probe_bytes(int width, int height, int spacing) {
  if (spacing <= 0 || width <= 0 || height <= 0) return 0;
  const std::size_t n = static_cast<std::size_t>((width + spacing - 1) / spacing) *
                        static_cast<std::size_t>((height + spacing - 1) / spacing);
  return n * (sizeof(V2d) + sizeof(PrimaryHit) + sizeof(std::uint8_t));
}

void probe_visibility(const Frame& f, const PrimaryIntersector& intersect,
                      const VisibilityProbeOptions& options, Plane<std::uint8_t>& mask,
                      VisibilityProbeStats* stats, VisibilityProbeWorkspace* workspace) {
  VisibilityProbeStats local;
  VisibilityProbeStats& st = stats ? *stats : local;
  st = VisibilityProbeStats{};
  const int w = f.width(), h = f.height(), s = options.spacing;
  if (s <= 0) return;
  if (mask.width() != w || mask.height() != h || f.depth.width() != w ||
      f.depth.height() != h || f.id.width() != w || f.id.height() != h)
    throw Error("visibility probes: frame " + std::to_string(f.index) +
                " and its mask differ in size");
  if (!intersect) throw Error("visibility probes: no tracer to probe with");
  if (!(options.depth_tolerance >= 0.0f) || !std::isfinite(options.depth_tolerance))
    throw Error("visibility probes: depth_tolerance must be finite and >= 0");
  VisibilityProbeWorkspace local_ws;
  VisibilityProbeWorkspace& ws = workspace ? *workspace : local_ws;
  const int nx = (w + s - 1) / s, ny = (h + s - 1) / s;
  auto probe_x = [&](int i) { return std::min(w - 1, i * s + s / 2); };
  auto probe_y = [&](int j) { return std::min(h - 1, j * s + s / 2); };
  ws.points.clear();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      ws.points.emplace_back(probe_x(i) + 0.5, probe_y(j) + 0.5);
  ws.hits.resize(ws.points.size());
  intersect(f.camera, ws.points, ws.hits);
  st.probes = ws.points.size();

  // A probe fails when its own pixel does not show what it hit.
  ws.failed.assign(ws.points.size(), 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int x = probe_x(i), y = probe_y(j);
      if (mask(x, y)) continue;  // traced anyway
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) +
                            static_cast<std::size_t>(i);
      const PrimaryHit& hit = ws.hits[k];
      if (shows(f, x, y, hit, options.depth_tolerance)) continue;
      ++st.failed;
      // Shown by a neighbour: a silhouette the warp put a pixel off (the coverage
      // antialiasing resolves it from its own rays). Else a surface the frame does not
      // show near the probe.
      bool nearby = false;
      for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1) && !nearby; ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1) && !nearby; ++xx)
          nearby = !mask(xx, yy) && shows(f, xx, yy, hit, options.depth_tolerance);
      if (!nearby) {
        ws.failed[k] = 1;
        ++st.unseen;
      }
    }
  if (st.unseen == 0 && static_cast<double>(st.failed) <=
                            options.whole_frame_share * static_cast<double>(st.probes))
    return;

  auto mark = [&](int x0, int y0, int x1, int y1) {
    for (int y = std::max(0, y0); y <= std::min(h - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(w - 1, x1); ++x) {
        std::uint8_t& m = mask(x, y);
        st.marked += m == 0;
        m = 1;
      }
  };
  if (static_cast<double>(st.failed) >
      options.whole_frame_share * static_cast<double>(st.probes)) {
    mark(0, 0, w - 1, h - 1);
    return;
  }
  // Out to the next probes on every side, where the wrong region ends.
  for (std::size_t k = 0; k < ws.failed.size(); ++k) {
    if (!ws.failed[k]) continue;
    const int x = probe_x(static_cast<int>(k % static_cast<std::size_t>(nx))),
              y = probe_y(static_cast<int>(k / static_cast<std::size_t>(nx)));
    mark(x - s, y - s, x + s, y + s);
  }
}

}  // namespace wt
