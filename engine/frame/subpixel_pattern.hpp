#pragma once
// The fixed sub-pixel sample positions of the reference: a 4 x 4 grid with a fixed
// jitter, ordered so that the first four are a rook pattern (one per quadrant, one per
// row and column), which the reference's first pass takes. The coverage antialiasing
// samples silhouettes at the same positions, so that where both refine they see the same
// samples.
#include "engine/util/vector.hpp"

#include <array>

namespace wt {

struct SubpixelPattern {
  static constexpr int kCount = 16;
  static constexpr int kRooks = 4;
  // The reference refines a pixel from its first kRooks samples to all kCount where those
  // differ by more than this on its refinement scale (the root of the clamped value).
  static constexpr float kRefineContrast = 1.0f / 32.0f;
  // Offsets inside the pixel, in [0, 1)^2 from its top-left corner, rooks first.
  std::array<V2f, kCount> offsets;
};

namespace detail {
inline SubpixelPattern make_subpixel_pattern() {
  static constexpr float jitter[16][2] = {
      {.31f, .62f}, {.77f, .14f}, {.52f, .91f}, {.08f, .43f}, {.66f, .28f}, {.19f, .84f},
      {.93f, .57f}, {.40f, .05f}, {.85f, .71f}, {.24f, .36f}, {.58f, .49f}, {.02f, .97f},
      {.47f, .22f}, {.71f, .66f}, {.13f, .11f}, {.89f, .80f}};
  std::array<V2f, 16> grid;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      grid[static_cast<std::size_t>(j * 4 + i)] =
          V2f((static_cast<float>(i) + jitter[j * 4 + i][0]) / 4.0f,
              (static_cast<float>(j) + jitter[j * 4 + i][1]) / 4.0f);
  const int rooks[4] = {1 * 4 + 0, 3 * 4 + 1, 0 * 4 + 2, 2 * 4 + 3};
  SubpixelPattern p;
  std::size_t k = 0;
  for (int r : rooks) p.offsets[k++] = grid[static_cast<std::size_t>(r)];
  for (int c = 0; c < 16; ++c)
    if (c != rooks[0] && c != rooks[1] && c != rooks[2] && c != rooks[3])
      p.offsets[k++] = grid[static_cast<std::size_t>(c)];
  return p;
}
}  // namespace detail

inline const SubpixelPattern& reference_subpixel_pattern() {
  static const SubpixelPattern p = detail::make_subpixel_pattern();
  return p;
}

}  // namespace wt
