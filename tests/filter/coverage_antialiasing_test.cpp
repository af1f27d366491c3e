// The coverage antialiasing on constructed scenes cast analytically (tests/filter/
// synthetic_frames.hpp): silhouettes at sub-pixel positions, a bar thinner than a pixel
// that no pixel centre sees, a small HDR emitter, odd sizes; interiors stay bit for bit.
// Two truths, both computed here from the scene: the box mean of each pixel's area (32 x
// 32 rays a pixel), and the reference's rule (`--mode reference`: the mean of its four
// rook samples, or of all sixteen where those differ by more than 1/32 on the root of the
// clamped value), which the resolve follows by design: it detects silhouettes with the
// same four rays, so a sliver that none of them sees is missed by both.
#include "engine/filter/coverage_antialiasing.hpp"
#include "engine/frame/subpixel_pattern.hpp"
#include "engine/util/error.hpp"
#include "tests/filter/synthetic_frames.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace wt {
namespace {

using testing::forward_camera;
using testing::Panel;
using testing::PanelScene;

V3f grey(float v) { return V3f(v, v, v); }

// The scene's rays as the resolve asks for them.
CoverageSampler sampler_of(const PanelScene& s, int* shaded = nullptr) {
  CoverageSampler c;
  c.intersect = [&s](const Camera& cam, std::span<const V2d> p, std::span<PrimaryHit> h) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const PanelScene::Hit hit = s.cast(cam, p[i].x, p[i].y);
      h[i] = PrimaryHit{hit.id, hit.depth};
    }
  };
  c.shade = [&s, shaded](const Camera& cam, std::span<const V2d> p, float,
                         std::span<V3f> out) {
    for (std::size_t i = 0; i < p.size(); ++i) out[i] = s.cast(cam, p[i].x, p[i].y).color;
    if (shaded) *shaded += static_cast<int>(p.size());
  };
  c.offsets = reference_subpixel_pattern().offsets;
  return c;
}

// The mean colour over each pixel's square: 32 x 32 rays on a regular grid.
Plane<V3f> box_mean(const PanelScene& s, const Camera& cam) {
  constexpr int n = 32;
  Plane<V3f> out(cam.width, cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      V3f sum(0, 0, 0);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          sum += s.cast(cam, x + (i + 0.5) / n, y + (j + 0.5) / n).color;
      out(x, y) = sum / static_cast<float>(n * n);
    }
  return out;
}

// The reference's rule at its sub-pixel positions, every sample cast exactly.
Plane<V3f> reference_rule(const PanelScene& s, const Camera& cam) {
  const SubpixelPattern& sp = reference_subpixel_pattern();
  Plane<V3f> out(cam.width, cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      V3f sum(0, 0, 0), lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
      const auto at = [&](int k) {
        const V2f o = sp.offsets[static_cast<std::size_t>(k)];
        return s.cast(cam, x + static_cast<double>(o.x), y + static_cast<double>(o.y))
            .color;
      };
      for (int k = 0; k < 4; ++k) {
        const V3f c = at(k);
        sum += c;
        for (int ch = 0; ch < 3; ++ch) {
          const float r = std::sqrt(std::clamp(c[ch], 0.0f, 1.0f));
          lo[ch] = std::min(lo[ch], r);
          hi[ch] = std::max(hi[ch], r);
        }
      }
      const V3f range = hi - lo;
      if (std::max({range.x, range.y, range.z}) > 1.0f / 32.0f) {
        for (int k = 4; k < 16; ++k) sum += at(k);
        out(x, y) = sum / 16.0f;
      } else {
        out(x, y) = sum / 4.0f;
      }
    }
  return out;
}

float error(const V3f& a, const V3f& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

// A white square over a dark wall, its edges at sub-pixel positions and not aligned with
// the pixels (the camera is turned a little).
PanelScene square_scene() {
  PanelScene s;
  s.panels.push_back(Panel{3.0, -0.613, 0.587, -0.43, 0.71, 2, 0,
                           [](double, double) { return grey(1.0f); }});
  s.panels.push_back(
      Panel{10.0, -50, 50, -50, 50, 1, 0, [](double, double) { return grey(0.05f); }});
  return s;
}

TEST(CoverageAntialiasing, SilhouettesApproachTheBoxMeanOfThePixelAndInteriorsStay) {
  const PanelScene s = square_scene();
  const Camera cam = forward_camera(V3d(0.01, 0.02, 0), 64, 48, 3.7);
  const Frame frame = s.render(cam);
  const Plane<V3f> truth = box_mean(s, cam), rule = reference_rule(s, cam);
  Plane<V3f> out;
  CoverageStats stats;
  coverage_antialias(frame, sampler_of(s), CoverageOptions{}, out, &stats);
  ASSERT_EQ(out.width(), 64);
  double one_sample = 0, resolved = 0, worst_rule = 0;
  int edges = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float e1 = error(frame.color[i], truth[i]);
    if (e1 < 1e-4f) {  // a pixel one surface covers whole keeps its colour exactly
      EXPECT_EQ(out[i], frame.color[i]) << "pixel " << i;
      continue;
    }
    ++edges;
    one_sample += e1;
    resolved += error(out[i], truth[i]);
    worst_rule = std::max(worst_rule, static_cast<double>(error(out[i], rule[i])));
  }
  ASSERT_GT(edges, 50);  // the square's outline: about 62 pixels
  one_sample /= edges;
  resolved /= edges;
  std::printf(
      "  %d silhouette pixels: mean error %.4f at one sample, %.4f resolved (worst %.6f "
      "from the reference's rule); %zu resolved, %zu rays\n",
      edges, one_sample, resolved, worst_rule, stats.silhouette_pixels, stats.rays);
  // The contrast is 0.95. A one-sample pixel is off by its uncovered share; the rooks
  // miss the silhouette in some pixels (as the reference's do), elsewhere 16 stratified
  // samples leave about a sixteenth.
  EXPECT_GT(one_sample, 0.15);
  EXPECT_LT(resolved, 0.35 * one_sample);
  // Both surfaces are uniform, so a sample's colour taken from a pixel nearby is its own:
  // the resolve is the reference's rule, sample for sample.
  EXPECT_LT(worst_rule, 1e-5);
  // Detection found most silhouettes (a pixel the edge only clips at a corner has no rook
  // there) and nothing beyond them.
  EXPECT_GE(stats.silhouette_pixels, static_cast<std::size_t>(edges) / 2);
  EXPECT_LE(stats.silhouette_pixels, static_cast<std::size_t>(edges));
}

// A vertical bar a third of a pixel wide, between two columns of pixel centres of
// bar_camera(): the border between columns 23 and 24 on the bar's plane.
Camera bar_camera() { return forward_camera(V3d(0, 0, 0), 48, 32); }
PanelScene bar_no_centre_sees(const Camera& cam) {
  const double z = 4.0;
  const double centre = cam.unproject(24.0, 16.0, z).x;
  const double px = std::abs(cam.unproject(25.0, 16.0, z).x - centre);  // a pixel there
  PanelScene s;
  s.panels.push_back(Panel{z, centre - px / 6, centre + px / 6, -10, 10, 2, 0,
                           [](double, double) { return grey(2.0f); }});
  return s;
}

TEST(CoverageAntialiasing, ABarThinnerThanAPixelThatNoCentreSeesKeepsItsEnergyAndWidth) {
  const Camera cam = bar_camera();
  const PanelScene s = bar_no_centre_sees(cam);
  const Frame frame = s.render(cam);
  for (std::size_t i = 0; i < frame.id.size(); ++i)
    ASSERT_EQ(frame.id[i], 0u) << "a pixel centre sees the bar";
  const Plane<V3f> truth = box_mean(s, cam), rule = reference_rule(s, cam);
  int shaded = 0;
  Plane<V3f> out;
  coverage_antialias(frame, sampler_of(s, &shaded), CoverageOptions{}, out);
  double energy = 0, truth_energy = 0, rule_energy = 0;
  int lit_columns_max = 0;
  for (int y = 4; y < 28; ++y) {
    int lit = 0;
    for (int x = 0; x < 48; ++x) {
      energy += out(x, y).x;
      truth_energy += truth(x, y).x;
      rule_energy += rule(x, y).x;
      lit += out(x, y).x > 0.0f ? 1 : 0;
    }
    lit_columns_max = std::max(lit_columns_max, lit);
  }
  std::printf(
      "  bar energy %.3f resolved, %.3f by the reference's rule, %.3f box mean; %d "
      "samples shaded\n",
      energy, rule_energy, truth_energy, shaded);
  EXPECT_GT(shaded, 0);  // no pixel shows the bar: its samples are shaded
  // Column 24 holds a rook inside the bar, column 23 none (the rooks' x: 0.17 to 0.76 of
  // a pixel; the bar covers its last sixth): both the reference and the resolve see the
  // bar in one column only, where a one-sample frame does not show it at all.
  EXPECT_NEAR(energy, rule_energy, 1e-4 * rule_energy);
  EXPECT_GT(energy, 0.5 * truth_energy);
  EXPECT_LE(lit_columns_max, 2);  // never wider than the two columns it crosses
}

TEST(CoverageAntialiasing, ASmallHdrEmitterKeepsItsEnergyAndDoesNotSpread) {
  const Camera cam = forward_camera(V3d(0, 0, 0), 32, 32);
  const double z = 5.0;
  // 2.3 x 1.7 pixels at 1e4 over a dim wall, its edges inside pixels 14..17 and 15..17.
  const V3d a = cam.unproject(14.8, 15.4, z), b = cam.unproject(17.1, 17.1, z);
  PanelScene s;
  s.panels.push_back(Panel{z, std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y),
                           std::max(a.y, b.y), 2, 0,
                           [](double, double) { return grey(1e4f); }});
  s.panels.push_back(
      Panel{9.0, -50, 50, -50, 50, 1, 0, [](double, double) { return grey(0.1f); }});
  const Frame frame = s.render(cam);
  const Plane<V3f> truth = box_mean(s, cam), rule = reference_rule(s, cam);
  Plane<V3f> out;
  coverage_antialias(frame, sampler_of(s), CoverageOptions{}, out);
  double energy = 0, truth_energy = 0, rule_energy = 0, one_sample = 0;
  int hot = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_TRUE(std::isfinite(out[i].x) && std::isfinite(out[i].y) &&
                std::isfinite(out[i].z));
    energy += out[i].x;
    truth_energy += truth[i].x;
    rule_energy += rule[i].x;
    one_sample += frame.color[i].x;
    hot += out[i].x > 1.0f ? 1 : 0;
  }
  std::printf(
      "  emitter energy %.0f resolved, %.0f by the reference's rule, %.0f box mean, %.0f "
      "at one sample\n",
      energy, rule_energy, truth_energy, one_sample);
  // The reference's own estimate, sample for sample (16 samples of an edge pixel of a
  // 1e4 emitter are worth 625 each: the box mean is not what either can reach).
  EXPECT_NEAR(energy, rule_energy, 1e-4 * rule_energy);
  // Only the 4 x 3 pixels it overlaps hold its light: nothing spreads past them.
  EXPECT_LE(hot, 12);
}

TEST(CoverageAntialiasing, OddSizesAndTheImageBorder) {
  const PanelScene s = square_scene();
  for (const auto& [w, h] :
       std::vector<std::pair<int, int>>{{1, 1}, {3, 2}, {17, 5}, {2, 31}}) {
    const Camera cam = forward_camera(V3d(0.3, -0.2, 0), w, h, 1.0);
    const Frame frame = s.render(cam);
    const Plane<V3f> rule = reference_rule(s, cam);
    Plane<V3f> out;
    coverage_antialias(frame, sampler_of(s), CoverageOptions{}, out);
    ASSERT_EQ(out.width(), w);
    ASSERT_EQ(out.height(), h);
    for (std::size_t i = 0; i < out.size(); ++i)
      EXPECT_LT(error(out[i], rule[i]), 1e-5f) << w << "x" << h << " pixel " << i;
  }
}

TEST(CoverageAntialiasing, RefusesWhatItCannotResolve) {
  const PanelScene s = square_scene();
  const Frame frame = s.render(forward_camera(V3d(0, 0, 0), 8, 8));
  Plane<V3f> out;
  CoverageOptions o;
  o.samples = 3;
  EXPECT_THROW(coverage_antialias(frame, sampler_of(s), o, out), Error);
  o.samples = 17;
  EXPECT_THROW(coverage_antialias(frame, sampler_of(s), o, out), Error);
  o = CoverageOptions{};
  o.depth_tolerance = std::nanf("");
  EXPECT_THROW(coverage_antialias(frame, sampler_of(s), o, out), Error);
  Frame bad = frame;
  bad.depth = Plane<float>(4, 4);
  EXPECT_THROW(coverage_antialias(bad, sampler_of(s), CoverageOptions{}, out), Error);
  EXPECT_THROW(coverage_antialias(frame, CoverageSampler{}, CoverageOptions{}, out),
               Error);
}

// Several colour planes over one geometry (the analysis's two warps) resolve as each
// does alone, bit for bit, with the rays traced once.
TEST(CoverageAntialiasing, TwoColourPlanesAtOnceEqualEachAlone) {
  const PanelScene s = square_scene();
  const Camera cam = forward_camera(V3d(0.3, -0.2, 0), 40, 30, 1.0);
  const Frame frame = s.render(cam);
  Frame other = frame;
  for (std::size_t i = 0; i < other.color.size(); ++i)
    other.color[i] = V3f(0.9f, 0.1f, 0.4f) * static_cast<float>(i % 7) + frame.color[i];
  Plane<V3f> alone_a, alone_b, both_a, both_b;
  CoverageStats one, two;
  coverage_antialias(frame, sampler_of(s), CoverageOptions{}, alone_a, &one);
  coverage_antialias(other, sampler_of(s), CoverageOptions{}, alone_b);
  const Plane<V3f>* in[] = {&frame.color, &other.color};
  Plane<V3f>* out[] = {&both_a, &both_b};
  coverage_antialias(frame, in, sampler_of(s), CoverageOptions{}, out, &two);
  ASSERT_GT(one.silhouette_pixels, 0u);
  EXPECT_EQ(one.rays, two.rays);  // traced once for both
  for (std::size_t i = 0; i < alone_a.size(); ++i) {
    ASSERT_EQ(alone_a[i], both_a[i]) << i;
    ASSERT_EQ(alone_b[i], both_b[i]) << i;
  }
  // As many outputs as inputs, none of them an input.
  Plane<V3f>* short_out[] = {&both_a};
  EXPECT_THROW(coverage_antialias(frame, in, sampler_of(s), CoverageOptions{}, short_out),
               Error);
  Plane<V3f> self = frame.color;
  const Plane<V3f>* in_self[] = {&self};
  Plane<V3f>* out_self[] = {&self};
  EXPECT_THROW(
      coverage_antialias(frame, in_self, sampler_of(s), CoverageOptions{}, out_self),
      Error);
}

// The detection modes against every pixel's rooks (the reference's detection): where a
// pixel centre or a probe meets a silhouette, following it finds the same pixels with
// a fraction of the rays; Grow alone misses a feature that no centre sees.
struct Detected {
  Plane<V3f> out;
  CoverageStats stats;
};
Detected detect(const PanelScene& s, const Frame& frame, CoverageDetection d) {
  Detected r;
  CoverageOptions o;
  o.detection = d;
  coverage_antialias(frame, sampler_of(s), o, r.out, &r.stats);
  return r;
}

int pixels_differing(const Plane<V3f>& a, const Plane<V3f>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i] ? 1 : 0;
  return n;
}

TEST(CoverageAntialiasing, FollowingTheSilhouettesFindsWhatEveryPixelsRooksFind) {
  // The square's outline, and a bar a third of a pixel wide at a slant (the camera
  // rolled by 4 degrees), which pixel centres see in some rows only.
  PanelScene bars = square_scene();
  bars.panels.insert(bars.panels.begin(),
                     Panel{2.0, 0.3, 0.3 + 0.0117, -5, 5, 3, 0,
                           [](double, double) { return grey(3.0f); }});
  const double roll = 4.0 * 3.14159265358979323846 / 180.0;
  const Camera cam =
      Camera::look_at(V3d(0.01, 0.02, 0), V3d(0.01, 0.02, 1),
                      V3d(std::sin(roll), std::cos(roll), 0), 60.0, 96, 64);
  const Frame frame = bars.render(cam);
  int bar_centres = 0;
  for (std::size_t i = 0; i < frame.id.size(); ++i)
    bar_centres += frame.id[i] == 3 ? 1 : 0;
  ASSERT_GT(bar_centres, 0);
  ASSERT_LT(bar_centres, 40);  // seen by a centre in some of its 64 rows only
  const Detected rooks = detect(bars, frame, CoverageDetection::Rooks);
  const Detected grow = detect(bars, frame, CoverageDetection::Grow);
  const Detected probes = detect(bars, frame, CoverageDetection::Probes);
  std::printf(
      "  silhouettes / rays: rooks %zu / %zu, grow %zu / %zu (%zu candidates), probes "
      "%zu / %zu (%zu probes); differing pixels: grow %d, probes %d\n",
      rooks.stats.silhouette_pixels, rooks.stats.rays, grow.stats.silhouette_pixels,
      grow.stats.rays, grow.stats.candidates, probes.stats.silhouette_pixels,
      probes.stats.rays, probes.stats.probes, pixels_differing(grow.out, rooks.out),
      pixels_differing(probes.out, rooks.out));
  ASSERT_GT(rooks.stats.silhouette_pixels, 100u);
  EXPECT_EQ(pixels_differing(probes.out, rooks.out), 0);
  EXPECT_EQ(pixels_differing(grow.out, rooks.out), 0);
  EXPECT_EQ(grow.stats.silhouette_pixels, rooks.stats.silhouette_pixels);
  EXPECT_LT(grow.stats.rays, rooks.stats.rays / 4);
  EXPECT_LT(probes.stats.rays, rooks.stats.rays / 2);
}

TEST(CoverageAntialiasing, OnlyTheProbesFindABarThatNoCentreSees) {
  // No centre sees the bar, the rooks of one column do.
  const Camera cam = bar_camera();
  const PanelScene s = bar_no_centre_sees(cam);
  const Frame frame = s.render(cam);
  const Detected rooks = detect(s, frame, CoverageDetection::Rooks);
  const Detected grow = detect(s, frame, CoverageDetection::Grow);
  const Detected probes = detect(s, frame, CoverageDetection::Probes);
  EXPECT_EQ(rooks.stats.silhouette_pixels, 32u);  // one column, every row
  EXPECT_EQ(pixels_differing(probes.out, rooks.out), 0);
  EXPECT_EQ(grow.stats.silhouette_pixels, 0u);
  EXPECT_EQ(pixels_differing(grow.out, frame.color), 0);
  EXPECT_EQ(grow.stats.rays, 0u);  // nothing next to another surface: no ray
}

TEST(CoverageAntialiasing,
     TheProbesFindBarsAlongRowsColumnsAndDiagonalsThatNoCentreSees) {
  // Bars a quarter of a pixel wide, upright, level and at +-45 degrees (the camera
  // rolled), at every placement between two lines of pixel centres: along such a line
  // every pixel meets the bar at the same place, so only a probe on the bar's side of
  // the pixel centre finds it: each line of pixels must probe every rook.
  int placements = 0;
  for (const double degrees : {45.0, -45.0, 0.0, 90.0}) {
    const double roll = degrees * 3.14159265358979323846 / 180.0;
    const Camera cam = Camera::look_at(
        V3d(0, 0, 0), V3d(0, 0, 1), V3d(std::sin(roll), std::cos(roll), 0), 60.0, 48, 48);
    const double z = 4.0;
    const double px =
        (cam.unproject(25.0, 24.0, z) - cam.unproject(24.0, 24.0, z)).length();
    for (int step = 0; step < 48; ++step) {
      const double x0 = step * px / 48;
      PanelScene s;
      s.panels = {Panel{z, x0, x0 + 0.25 * px, -20, 20, 2, 0,
                        [](double, double) { return grey(2.0f); }}};
      const Frame frame = s.render(cam);
      bool seen = false;
      for (std::size_t i = 0; i < frame.id.size(); ++i) seen = seen || frame.id[i] != 0;
      if (seen) continue;  // a centre sees it: the growth's case, tested above
      const Detected rooks = detect(s, frame, CoverageDetection::Rooks);
      // No rook sees it either (the reference misses it as well): nothing to find.
      if (rooks.stats.silhouette_pixels < 20) continue;
      ++placements;
      const Detected probes = detect(s, frame, CoverageDetection::Probes);
      EXPECT_EQ(probes.stats.silhouette_pixels, rooks.stats.silhouette_pixels)
          << degrees << " degrees, placement " << step;
      EXPECT_EQ(pixels_differing(probes.out, rooks.out), 0)
          << degrees << " degrees, placement " << step;
    }
  }
  std::printf("  %d placements that the rooks see and no pixel centre does\n",
              placements);
  EXPECT_GE(placements, 8);
}
}  // namespace
}  // namespace wt
