// Constructed cases of the motion-compensated filter: no ghosting behind a moving edge,
// no smearing of reflections, the ends of the walkthrough, invalid flow, odd sizes, HDR,
// the background at infinity, and determinism across thread counts.
#include "engine/filter/motion_compensated_filter.hpp"
#include "engine/util/error.hpp"
#include "tests/filter/synthetic_frames.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace wt {
namespace {

using testing::forward_camera;
using testing::Panel;
using testing::PanelScene;
using testing::window_of;
using Variant = FilterOptions::Variant;

V3f constant(float v) { return V3f(v, v, v); }

// A near white square over a far dark wall, the camera sliding sideways: the square moves
// about 3 px per frame, the wall under 1.
PanelScene edge_scene(std::uint32_t square_id) {
  PanelScene s;
  s.panels.push_back(Panel{3.0, -0.6, 0.6, -0.6, 0.6, square_id, 0,
                           [](double, double) { return constant(1.0f); }});
  s.panels.push_back(Panel{10.0, -50, 50, -50, 50, 1, 0,
                           [](double, double) { return constant(0.05f); }});
  return s;
}

// The truth for a frame that shows one surface: the paper's spatial filter written out
// here, a separable 5-tap Gaussian of sigma 0.65 px (FilterOptions' defaults),
// normalised, of the frame's own colours, at pixels 2 or more from the border (where the
// whole support is inside). Not the filter's code: its SpatialOnly variant is what is
// tested.
Plane<V3f> gaussian_5x5(const Frame& f, double sigma = 0.65) {
  double w[5], sum = 0;
  for (int k = -2; k <= 2; ++k)
    sum += w[k + 2] = std::exp(-0.5 * k * k / (sigma * sigma));
  Plane<V3f> out(f.width(), f.height(), V3f(0, 0, 0));
  for (int y = 2; y + 2 < f.height(); ++y)
    for (int x = 2; x + 2 < f.width(); ++x) {
      V3f acc(0, 0, 0);
      for (int j = -2; j <= 2; ++j)
        for (int i = -2; i <= 2; ++i)
          acc += f.color(x + i, y + j) *
                 static_cast<float>(w[i + 2] * w[j + 2] / (sum * sum));
      out(x, y) = acc;
    }
  return out;
}

bool interior(const Frame& f, std::size_t i) {
  const int x = static_cast<int>(i % static_cast<std::size_t>(f.width())),
            y = static_cast<int>(i / static_cast<std::size_t>(f.width()));
  return x >= 2 && y >= 2 && x + 2 < f.width() && y + 2 < f.height();
}

std::vector<Frame> sliding(const PanelScene& s, int width, int height, double step,
                           int count = 9, double yaw_step = 0) {
  std::vector<Frame> frames;
  for (int k = 0; k < count; ++k)
    frames.push_back(s.render(forward_camera(V3d(step * (k - count / 2), 0, 0), width,
                                             height, yaw_step * (k - count / 2)),
                              k));
  return frames;
}

// Chebyshev distance of each pixel to the nearest pixel of another id or depth class.
Plane<int> edge_distance(const Frame& f) {
  const int w = f.width(), h = f.height();
  Plane<int> d(w, h, 1 << 20);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int yy = std::max(0, y - 6); yy <= std::min(h - 1, y + 6); ++yy)
        for (int xx = std::max(0, x - 6); xx <= std::min(w - 1, x + 6); ++xx)
          if (f.id(xx, yy) != f.id(x, y) ||
              std::abs(f.depth(xx, yy) - f.depth(x, y)) > 0.5f)
            d(x, y) = std::min(d(x, y), std::max(std::abs(xx - x), std::abs(yy - y)));
  return d;
}

void expect_no_trail(std::uint32_t square_id) {
  const std::vector<Frame> frames = sliding(edge_scene(square_id), 120, 90, 0.15);
  const std::vector<const Frame*> win = window_of(frames);
  const Plane<V3f> out = filter_frame(win, 4);
  const Plane<int> dist = edge_distance(frames[4]);
  int checked = 0;
  double worst = 0;
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      if (dist(x, y) <= 2) continue;  // within the spatial support (5 taps) of an edge
      ++checked;
      worst = std::max(
          worst, static_cast<double>(std::abs(out(x, y).x - frames[4].color(x, y).x)));
    }
  EXPECT_GT(checked, 5000);
  EXPECT_LT(worst, 1e-5) << "a trail of another surface beyond the spatial support";
}

TEST(MotionCompensatedFilter, MovingEdgeLeavesNoTrailBeyondTheSpatialSupport) {
  expect_no_trail(2);
}

TEST(MotionCompensatedFilter, MovingEdgeOfTheSameObjectIsSeparatedByDepth) {
  expect_no_trail(1);
}

TEST(MotionCompensatedFilter, TracksATexturedSurfaceBetterThanTheTimeAxis) {
  // A band-limited texture on a wall: the filter along the trajectory reproduces the
  // centre frame's spatial filter almost exactly; the same taps at fixed pixels blur it.
  PanelScene s;
  s.panels.push_back(Panel{4.0, -50, 50, -50, 50, 1, 0, [](double x, double y) {
                             return V3f(static_cast<float>(0.5 + 0.4 * std::sin(6.0 * x)),
                                        static_cast<float>(0.5 + 0.4 * std::cos(5.0 * y)),
                                        0.5f);
                           }});
  const std::vector<Frame> frames = sliding(s, 80, 60, 0.05);
  const std::vector<const Frame*> win = window_of(frames);
  FilterOptions spatial;
  spatial.variant = Variant::SpatialOnly;
  FilterOptions axis;
  axis.variant = Variant::TimeAxis;
  const Plane<V3f> truth = gaussian_5x5(frames[4]), own = filter_frame(win, 4, spatial),
                   mc = filter_frame(win, 4), ta = filter_frame(win, 4, axis);
  double e_mc = 0, e_ta = 0, e_own = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (!interior(frames[4], i)) continue;
    e_own = std::max(e_own, static_cast<double>(std::abs(own[i].x - truth[i].x)));
    e_mc = std::max(e_mc, static_cast<double>(std::abs(mc[i].x - truth[i].x)));
    e_ta = std::max(e_ta, static_cast<double>(std::abs(ta[i].x - truth[i].x)));
  }
  EXPECT_LT(e_own, 1e-5);  // the spatial variant is the written-out Gaussian
  EXPECT_LT(e_mc, 0.01);
  EXPECT_GT(e_ta, 5 * e_mc);
}

TEST(MotionCompensatedFilter, AntialiasedObjectsPassThroughAwayFromTheirSilhouettes) {
  // The near square (id 2) over the far wall (id 1), both carrying texture: with the
  // square marked antialiased, its interior pixels are the centre frame's own; its
  // silhouette and the wall are filtered exactly as without the mark.
  PanelScene s = edge_scene(2);
  for (Panel& p : s.panels)
    p.color = [](double x, double y) {
      return V3f(static_cast<float>(0.5 + 0.4 * std::sin(40.0 * x)),
                 static_cast<float>(0.5 + 0.4 * std::cos(37.0 * y)), 0.5f);
    };
  const std::vector<Frame> frames = sliding(s, 120, 90, 0.15);
  const std::vector<const Frame*> win = window_of(frames);
  FilterOptions marked;
  marked.antialiased_objects = {0, 0, 1};
  const Plane<V3f> plain = filter_frame(win, 4), kept = filter_frame(win, 4, marked);
  const Frame& c = frames[4];
  int interior = 0, silhouette = 0, changed_by_filter = 0;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) {
      bool inside = c.id(x, y) == 2;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          inside = inside && c.id(std::clamp(x + dx, 0, c.width() - 1),
                                  std::clamp(y + dy, 0, c.height() - 1)) == 2;
      if (inside) {
        ++interior;
        ASSERT_EQ(kept(x, y), c.color(x, y)) << x << "," << y;
        changed_by_filter += plain(x, y) != c.color(x, y);
      } else {
        silhouette += c.id(x, y) == 2;
        ASSERT_EQ(kept(x, y), plain(x, y)) << x << "," << y;
      }
    }
  EXPECT_GT(interior, 100);
  EXPECT_GT(silhouette, 20);
  EXPECT_GT(changed_by_filter, interior / 2);  // the mark is what kept them
}

// A mirror whose reflected pattern slides against the surface's own motion: with the
// reduced support its pixels are the spatial filter of the centre frame alone.
std::vector<Frame> mirror_frames(std::uint8_t material) {
  PanelScene s;
  s.panels.push_back(Panel{4.0, -50, 50, -50, 50, 1, material,
                           [](double, double) { return constant(0.5f); }});
  std::vector<Frame> frames = sliding(s, 64, 48, 0.1);
  for (std::size_t k = 0; k < frames.size(); ++k)
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        const double phase =
            (x + 4.0 * static_cast<double>(k)) * 0.7;  // 4 px per frame, in the image
        frames[k].color(x, y) = constant(static_cast<float>(0.5 + 0.4 * std::sin(phase)));
      }
  return frames;
}

TEST(MotionCompensatedFilter, ReflectionsOnAMirrorAreNotSmeared) {
  const std::vector<Frame> frames =
      mirror_frames(static_cast<std::uint8_t>(MaterialClass::Mirror));
  const std::vector<const Frame*> win = window_of(frames);
  FilterOptions spatial;
  spatial.variant = Variant::SpatialOnly;
  const Plane<V3f> truth = filter_frame(win, 4, spatial);
  const Plane<V3f> out = filter_frame(win, 4);
  for (std::size_t i = 0; i < truth.size(); ++i)
    ASSERT_EQ(out[i].x, truth[i].x) << "pixel " << i;
  // ... and that is the centre frame's Gaussian, written out independently.
  const Plane<V3f> gauss = gaussian_5x5(frames[4]);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (interior(frames[4], i)) {
      ASSERT_NEAR(out[i].x, gauss[i].x, 1e-5) << "pixel " << i;
    }
  }
  // The control: with the full support the reflection would smear.
  FilterOptions full;
  full.specular_temporal_taps = 9;
  const Plane<V3f> smeared = filter_frame(win, 4, full);
  double diff = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    diff = std::max(diff, static_cast<double>(std::abs(smeared[i].x - truth[i].x)));
  EXPECT_GT(diff, 0.1);
}

TEST(MotionCompensatedFilter, GlossyPixelsUseOnlyTheNearestFrames) {
  std::vector<Frame> frames =
      mirror_frames(static_cast<std::uint8_t>(MaterialClass::Glossy));
  const Plane<V3f> a = filter_frame(window_of(frames), 4);
  for (int k : {0, 1, 2, 6, 7, 8})
    frames[static_cast<std::size_t>(k)].color.fill(constant(100.0f));
  const Plane<V3f> b = filter_frame(window_of(frames), 4);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].x, b[i].x) << "pixel " << i;
}

void expect_sane(const Plane<V3f>& out, float lo, float hi) {
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(out[i][c])) << "pixel " << i;
      ASSERT_GE(out[i][c], lo * 0.9999f) << "pixel " << i;
      ASSERT_LE(out[i][c], hi * 1.0001f) << "pixel " << i;
    }
}

TEST(MotionCompensatedFilter, EndsOfTheWalkthroughUseTheTapsThatExist) {
  const std::vector<Frame> frames = sliding(edge_scene(2), 48, 36, 0.15);
  std::vector<const Frame*> win = window_of(frames);
  // The first frame of a walkthrough: nothing before it; the last: nothing after it.
  for (int centre : {0, 8}) expect_sane(filter_frame(win, centre), 0.05f, 1.0f);
  // A window of one frame is the spatial filter.
  FilterOptions spatial;
  spatial.variant = Variant::SpatialOnly;
  std::vector<const Frame*> alone(9, nullptr);
  alone[4] = &frames[4];
  const Plane<V3f> a = filter_frame(alone, 4), b = filter_frame(win, 4, spatial);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].x, b[i].x);
  // Nulls inside the span, and a span shorter than the support.
  win[1] = nullptr;
  win[6] = nullptr;
  expect_sane(filter_frame(win, 4), 0.05f, 1.0f);
  expect_sane(filter_frame(std::span<const Frame* const>(win.data() + 3, 3), 1), 0.05f,
              1.0f);
}

TEST(MotionCompensatedFilter, InvalidFlowGivesFiniteValues) {
  // The camera turns 40 degrees a frame: far neighbours see none of the centre's points
  // (outside the image or behind the camera).
  PanelScene s = edge_scene(2);
  s.sky = [](const V3d& d) {
    return V3f(0.2f + 0.1f * static_cast<float>(d.x), 0.3f, 0.4f);
  };
  const std::vector<Frame> frames = sliding(s, 40, 30, 0.2, 9, 40.0);
  expect_sane(filter_frame(window_of(frames), 4), 0.05f, 1.0f);
}

TEST(MotionCompensatedFilter, OddSizesAndHdrValues) {
  PanelScene s = edge_scene(2);
  s.panels[0].color = [](double x, double) { return constant(x > 0 ? 5.0e4f : 1.0f); };
  for (auto [w, h] :
       {std::pair{1, 1}, std::pair{3, 2}, std::pair{2, 3}, std::pair{7, 5}}) {
    const std::vector<Frame> frames = sliding(s, w, h, 0.05);
    for (Variant v :
         {Variant::MotionCompensated, Variant::SpatialOnly, Variant::TimeAxis}) {
      FilterOptions o;
      o.variant = v;
      const Plane<V3f> out = filter_frame(window_of(frames), 4, o);
      ASSERT_EQ(out.width(), w);
      ASSERT_EQ(out.height(), h);
      expect_sane(out, 0.05f, 5.0e4f);
    }
  }
}

TEST(MotionCompensatedFilter, BackgroundAtInfinityFollowsTheRotation) {
  // Only sky, the camera turning 1 degree a frame (about 1.6 px at 96x72): the filter
  // follows the rotation; at fixed pixels the pattern would blur.
  PanelScene s;
  s.sky = [](const V3d& d) {
    return V3f(static_cast<float>(0.5 + 0.4 * std::sin(40.0 * d.x)),
               static_cast<float>(0.5 + 0.4 * std::cos(30.0 * d.y)), 0.5f);
  };
  const std::vector<Frame> frames = sliding(s, 96, 72, 0.0, 9, 1.0);
  const std::vector<const Frame*> win = window_of(frames);
  FilterOptions axis;
  axis.variant = Variant::TimeAxis;
  const Plane<V3f> truth = gaussian_5x5(frames[4]), mc = filter_frame(win, 4),
                   ta = filter_frame(win, 4, axis);
  double e_mc = 0, e_ta = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (!interior(frames[4], i)) continue;
    e_mc += std::abs(mc[i].x - truth[i].x);
    e_ta += std::abs(ta[i].x - truth[i].x);
  }
  EXPECT_LT(e_mc, 0.25 * e_ta);
  expect_sane(mc, 0.1f, 0.9f);
}

TEST(MotionCompensatedFilter, OneAndTwoThreadsAreBitIdentical) {
  PanelScene s = edge_scene(2);
  s.panels[1].color = [](double x, double y) {
    return V3f(static_cast<float>(0.5 + 0.4 * std::sin(9.0 * x)),
               static_cast<float>(0.5 + 0.4 * std::sin(7.0 * y)), 0.3f);
  };
  s.sky = [](const V3d& d) {
    return V3f(0.3f, 0.3f, 0.3f + 0.2f * static_cast<float>(d.y));
  };
  const std::vector<Frame> frames = sliding(s, 641, 479, 0.1, 9, 0.5);
  for (Variant v : {Variant::MotionCompensated, Variant::TimeAxis}) {
    FilterOptions one, two;
    one.variant = two.variant = v;
    one.threads = 1;
    two.threads = 2;
    const Plane<V3f> a = filter_frame(window_of(frames), 4, one),
                     b = filter_frame(window_of(frames), 4, two);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.bytes()), 0);
  }
}

TEST(MotionCompensatedFilter, RefusesInvalidInput) {
  const std::vector<Frame> frames = sliding(edge_scene(2), 8, 6, 0.1, 3);
  std::vector<const Frame*> win = window_of(frames);
  FilterOptions even;
  even.temporal_taps = 8;
  EXPECT_THROW(filter_frame(win, 1, even), Error);
  FilterOptions sigma;
  sigma.sigma_space = 0;
  EXPECT_THROW(filter_frame(win, 1, sigma), Error);
  EXPECT_THROW(filter_frame(win, 3), Error);
  win[1] = nullptr;
  EXPECT_THROW(filter_frame(win, 1), Error);
  Frame broken = frames[0];
  broken.depth = Plane<float>(3, 3);
  win[1] = &broken;
  EXPECT_THROW(filter_frame(win, 1), Error);
  EXPECT_EQ(filter_working_set_bytes(640, 480), 3u * 640u * 480u * sizeof(V3f));
}

}  // namespace
}  // namespace wt
