// The tile pattern's prefilter: the closed form against brute-force integration, the
// footprints from ray differentials (primary and through mirrors), and what it does to
// rendered images (a far grazing floor near the pattern's mean at one sample per pixel;
// a near floor at full contrast).
#include "engine/filter/filter_quality.hpp"
#include "engine/scene/builder.hpp"
#include "engine/scene/builtin_scenes.hpp"
#include "engine/texture/footprint.hpp"
#include "engine/texture/pattern.hpp"
#include "engine/trace/surface.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

namespace wt {
namespace {

constexpr double kHalf = 0.03;  // half a period: the atrium's tiles

// The wave the tiles are made of, point-wise, from the cell parity.
double square_wave(double x, double h) {
  return (static_cast<long long>(std::floor(x / h)) & 1) ? -1.0 : 1.0;
}

// Midpoint rule with n samples over [x - w/2, x + w/2].
double brute_force_mean(double x, double h, double w, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += square_wave(x - 0.5 * w + (i + 0.5) * w / n, h);
  return sum / n;
}

Material tiles() {
  Material m;
  m.name = "tiles";
  m.diffuse = V3f(0.8f, 0.75f, 0.7f);
  m.pattern = Pattern::Tiles;
  m.pattern_period = static_cast<float>(2 * kHalf);
  m.pattern_color = V3f(0.1f, 0.1f, 0.1f);
  return m;
}

TEST(TextureFilter, ClosedFormMatchesBruteForceIntegrationOverRandomBoxes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), width(0.0, 10.0 * kHalf);
  for (int i = 0; i < 200; ++i) {
    const double x = pos(rng), w = i < 10 ? 1e-3 * kHalf * (i + 1) : width(rng);
    // At most 11 edges in the box, each off by at most half a sample: 11 / (2n) < 2e-5.
    EXPECT_NEAR(box_filtered_square_wave(x, kHalf, w),
                brute_force_mean(x, kHalf, w, 400000), 1e-4)
        << "x " << x << " w " << w;
  }
  // Whole periods average to exactly nothing; a zero width is the point value.
  EXPECT_NEAR(box_filtered_square_wave(0.0123, kHalf, 4 * kHalf), 0.0, 1e-12);
  EXPECT_EQ(box_filtered_square_wave(0.01, kHalf, 0.0), 1.0);
  EXPECT_EQ(box_filtered_square_wave(0.04, kHalf, 0.0), -1.0);
  EXPECT_EQ(box_filtered_square_wave(-0.01, kHalf, 0.0), -1.0);
  EXPECT_EQ(box_filtered_square_wave(0.0, kHalf, 0.0), 1.0);
}

TEST(TextureFilter, FadeKeepsTheBoxUpToTwoPeriodsAndReachesTheMeanAtFour) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), width(0.0, 4.0 * kHalf);
  for (int i = 0; i < 100; ++i) {
    const double x = pos(rng), w = width(rng);
    EXPECT_EQ(filtered_square_wave(x, kHalf, w), box_filtered_square_wave(x, kHalf, w));
  }
  for (int i = 0; i < 100; ++i) {
    const double x = pos(rng), w = 4 * kHalf + (i + 0.5) * (4 * kHalf / 100);
    const double f = filtered_square_wave(x, kHalf, w);
    EXPECT_LE(std::abs(f), std::abs(box_filtered_square_wave(x, kHalf, w)) + 1e-15);
    EXPECT_LE(std::abs(f), kHalf / w + 1e-12);  // the box's residual bound, h / w
  }
  // Continuous where the fade ends; nothing beyond.
  EXPECT_NEAR(filtered_square_wave(0.017, kHalf, 8 * kHalf - 1e-9), 0.0, 1e-9);
  EXPECT_EQ(filtered_square_wave(0.017, kHalf, 8 * kHalf), 0.0);
  EXPECT_EQ(filtered_square_wave(0.017, kHalf, 1e30), 0.0);
  EXPECT_EQ(filtered_square_wave(0.017, kHalf, std::numeric_limits<double>::infinity()),
            0.0);
  EXPECT_EQ(filtered_square_wave(0.017, kHalf, std::numeric_limits<double>::quiet_NaN()),
            0.0);
}

TEST(TextureFilter, FilteredAlbedoIsTheBoxMeanOfThePointPattern) {
  // A box on the floor (y = 0, no width in y): the mean of the point-sampled albedo on a
  // 2000 x 2000 grid, whose error is at most half a row per edge (<= 10 edges: 2.5e-3).
  const Material m = tiles();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(-2.0f, 2.0f),
      width(0.2f * static_cast<float>(kHalf), 4.0f * static_cast<float>(kHalf));
  const int n = 2000;
  for (int b = 0; b < 4; ++b) {
    const V3f c(pos(rng), 0.0f, pos(rng));
    const float wx = width(rng), wz = width(rng);
    double sum = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const V3f p(c.x - 0.5f * wx + (static_cast<float>(i) + 0.5f) * wx / n, 0.0f,
                    c.z - 0.5f * wz + (static_cast<float>(j) + 0.5f) * wz / n);
        sum += albedo_at(m, p).x;
      }
    EXPECT_NEAR(albedo_at(m, c, Footprint{V3f(wx, 0, 0), V3f(0, 0, wz)}).x,
                sum / (double(n) * n), 2.5e-3)
        << "box " << b;
  }
  // No footprint: the point pattern, both colours.
  EXPECT_EQ(albedo_at(m, V3f(0.01f, 0, 0.01f), Footprint{}), m.diffuse);
  EXPECT_EQ(albedo_at(m, V3f(0.04f, 0, 0.01f), Footprint{}), m.pattern_color);
}

TEST(TextureFilter, MoreTapsFollowAShearedFootprintCloser) {
  // A long thin parallelogram along the floor's diagonal (what a curved lens makes of a
  // pixel): its bounding boxes blur; cut into more parts, the boxes follow its shape.
  // Against the mean of the point pattern over the parallelogram (400 x 400 points),
  // summed over 20 placements, 4 x 4 is closer than 2 x 2, and 1 x 1 the farthest.
  const Material m = tiles();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> pos(-2.0f, 2.0f);
  const float h = static_cast<float>(kHalf);
  const V3f a = V3f(1, 0, 1) * (1.5f * h), b = V3f(1, 0, -1) * (0.15f * h);
  double error[3] = {0, 0, 0};
  const int taps[3] = {1, 2, 4};
  const int n = 400;
  for (int k = 0; k < 20; ++k) {
    const V3f c(pos(rng), 0.0f, pos(rng));
    double sum = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float u = (static_cast<float>(i) + 0.5f) / n - 0.5f,
                    v = (static_cast<float>(j) + 0.5f) / n - 0.5f;
        sum += albedo_at(m, c + a * u + b * v).x;
      }
    const double want = sum / (double(n) * n);
    for (int t = 0; t < 3; ++t)
      error[t] += std::abs(albedo_at(m, c, Footprint{a, b, taps[t]}).x - want);
  }
  std::printf("  summed error 1 x 1 %.4f, 2 x 2 %.4f, 4 x 4 %.4f\n", error[0], error[1],
              error[2]);
  EXPECT_LT(error[2], error[1]);
  EXPECT_LT(error[1], error[0]);
  // Taps beyond the cap, zero or negative ones are clamped, never a failure.
  for (int t : {0, -3, 1000})
    EXPECT_TRUE(std::isfinite(albedo_at(m, V3f(0.3f, 0, 0.2f), Footprint{a, b, t}).x));
}

TEST(TextureFilter, PreparedFilterIsTheTapsFormulaForEveryTapCountAndPoint) {
  // PatternFilter computes each axis' box means over all taps at once; here the same
  // formula one tap at a time from the 1D closed form: the mean over taps x taps parts
  // of the product of three filtered waves (footprints below two periods: no fade). One
  // prepared filter serves many points (as a pixel's samples share one), on the floor
  // (the y axis flat) and on a tilted surface (all three axes move).
  const Material m = tiles();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> pos(-1.0f, 1.0f), len(0.05f, 1.5f);
  const double h = 0.5 * static_cast<double>(m.pattern_period);  // as the material's
  double worst = 0;
  int checked = 0;
  for (const bool flat : {true, false})
    for (int taps = 1; taps <= 8; ++taps)
      for (int k = 0; k < 6; ++k) {
        const float s = static_cast<float>(h);
        const V3f a(len(rng) * s, flat ? 0.0f : len(rng) * s * 0.5f, len(rng) * s),
            b(-len(rng) * s * 0.7f, flat ? 0.0f : len(rng) * s, len(rng) * s * 0.4f);
        const Footprint f{a, b, taps};
        const PatternFilter filter(m, f);
        const V3f w = box_widths(f);
        for (int q = 0; q < 20; ++q) {
          const V3f p(pos(rng), flat ? 0.013f : pos(rng), pos(rng));
          double v = 0;
          for (int j = 0; j < taps; ++j)
            for (int i = 0; i < taps; ++i) {
              const double oi = (i + 0.5) / taps - 0.5, oj = (j + 0.5) / taps - 0.5;
              double prod = 1;
              for (int axis = 0; axis < 3; ++axis)
                prod *= box_filtered_square_wave(p[axis] + oi * a[axis] + oj * b[axis], h,
                                                 static_cast<double>(w[axis]) / taps);
              v += prod;
            }
          v /= taps * taps;
          const float t = static_cast<float>(0.5 * (1.0 + v));
          const V3f want = m.diffuse * t + m.pattern_color * (1.0f - t);
          const V3f got = filter.albedo(p);
          EXPECT_EQ(got, albedo_at(m, p, f));  // a prepared filter keeps no state
          for (int c = 0; c < 3; ++c)
            worst = std::max(worst, static_cast<double>(std::abs(got[c] - want[c])));
          ++checked;
        }
      }
  std::printf("  %d points, largest difference %.3g\n", checked, worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(TextureFilter, BatchedPointsGiveEachPointsAlbedoBitForBit) {
  // PatternFilter::albedos (a pixel's samples at once) against albedo() one point at a
  // time: every tap count, the floor and a tilted surface, footprints inside one cell,
  // across cells and faded out (up to five periods), batches of 1 to 16 points.
  const Material m = tiles();
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> pos(-1.0f, 1.0f), len(0.001f, 5.0f);
  const float s = m.pattern_period;
  int checked = 0;
  for (const bool flat : {true, false})
    for (int taps = 1; taps <= 8; ++taps)
      for (int k = 0; k < 8; ++k) {
        const V3f a(len(rng) * s, flat ? 0.0f : len(rng) * s * 0.5f, len(rng) * s * 0.3f),
            b(-len(rng) * s * 0.2f, flat ? 0.0f : len(rng) * s * 0.1f, len(rng) * s);
        const PatternFilter filter(m, Footprint{a, b, taps});
        for (int count = 1; count <= PatternFilter::kMaxPoints; count += 5) {
          V3f points[PatternFilter::kMaxPoints], got[PatternFilter::kMaxPoints];
          for (int q = 0; q < count; ++q)
            points[q] = V3f(pos(rng), flat ? 0.013f : pos(rng), pos(rng));
          filter.albedos(points, count, got);
          for (int q = 0; q < count; ++q) {
            const V3f want = filter.albedo(points[q]);
            ASSERT_EQ(std::memcmp(&got[q], &want, sizeof(V3f)), 0)
                << "taps " << taps << " point " << q << " of " << count;
            ++checked;
          }
        }
      }
  EXPECT_EQ(checked, 2 * 8 * 8 * (1 + 6 + 11 + 16));
  // A material without tiles: its diffuse colour for every point.
  Material plain = m;
  plain.pattern = Pattern::None;
  const PatternFilter none(plain, Footprint{});
  V3f p[2] = {V3f(0, 0, 0), V3f(1, 2, 3)}, out[2];
  none.albedos(p, 2, out);
  EXPECT_EQ(out[0], plain.diffuse);
  EXPECT_EQ(out[1], plain.diffuse);
}

TEST(TextureFilter, FootprintsStayFiniteFromZeroToTangentRays) {
  const Material m = tiles();
  const V3f mean = mean_albedo(m);
  const V3f p(0.4f, 0.0f, -1.3f), n(0, 1, 0);
  const V3f ex(0.01f, 0, 0), ey(0, -0.006f, 0.008f);
  // A zero footprint is the point value.
  const Footprint none = pixel_footprint(V3f(0, -1, 0), n, 0.0f, ex, ey);
  EXPECT_EQ(none.dpdx, V3f(0, 0, 0));
  EXPECT_EQ(none.dpdy, V3f(0, 0, 0));
  EXPECT_EQ(albedo_at(m, p, none), albedo_at(m, p));
  // A huge footprint is the mean colour; so are infinite and NaN widths.
  const float inf = std::numeric_limits<float>::infinity();
  for (const Footprint& fp : {Footprint{V3f(1e30f, 0, 0), V3f(0, 0, 1e30f)},
                              Footprint{V3f(inf, inf, inf), V3f(0, 0, 0)},
                              Footprint{V3f(std::nanf(""), 0, 0), V3f(0, 0, 0)}}) {
    const V3f a = albedo_at(m, p, fp);
    EXPECT_NEAR(a.x, mean.x, 1e-6f);
    EXPECT_NEAR(a.z, mean.z, 1e-6f);
  }
  // Rays along the plane, exactly and nearly: finite widths, finite albedo.
  for (const V3f& wi :
       {V3f(1, 0, 0), V3f(0.6f, -1e-12f, 0.8f), V3f(0.6f, -1e-5f, 0.8f).normalized()}) {
    const RayDifferential across{V3f(0, 0, 0), V3f(0, 0, 0), V3f(0.01f, 0, 0),
                                 V3f(0, 0, 0.01f)};
    const RayDifferential at = transfer(across, wi, 5.0f, n);
    for (const Footprint& fp :
         {pixel_footprint(wi, n, 25.0f, ex, ey), Footprint{at.dpdx, at.dpdy}}) {
      const V3f w = box_widths(fp);
      EXPECT_TRUE(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z)) << w;
      const V3f c = albedo_at(m, p, fp);
      EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
    }
  }
  // On an axis-aligned plane the width along the normal is exactly zero: the floor at
  // y = 0 lies on a cell boundary in y, and any width there would grey it out.
  const V3f wi = V3f(0.3f, -0.5f, 0.7f).normalized();
  EXPECT_EQ(box_widths(pixel_footprint(wi, n, 7.0f, ex, ey)).y, 0.0f);
  // The same for a secondary ray's differential carried onto the plane (a mirror's or a
  // lens's ray), whatever its directions' differentials.
  for (const V3f& dir : {wi, V3f(0, -1, 0)}) {
    const RayDifferential r{V3f(0.001f, 0.002f, 0), V3f(0, 0.003f, 0.001f),
                            V3f(0.01f, 0.02f, 0.003f), V3f(-0.004f, 0.01f, 0.02f)};
    const RayDifferential at = transfer(r, dir, 3.0f, n);
    EXPECT_EQ(box_widths(Footprint{at.dpdx, at.dpdy}).y, 0.0f);
  }
}

TEST(TextureFilter, PrimaryFootprintOfARayAlongTheNormal) {
  const V3f n(0, 1, 0);
  // A primary differential of a ray along the normal is the offset itself.
  const Footprint d =
      pixel_footprint(V3f(0, -1, 0), n, 2.0f, V3f(0.01f, 0, 0), V3f(0, 0, 0.02f));
  EXPECT_NEAR((d.dpdx - V3f(0.02f, 0, 0)).length(), 0.0f, 1e-7f);
  EXPECT_NEAR((d.dpdy - V3f(0, 0, 0.04f)).length(), 0.0f, 1e-7f);
}

// A tiled floor and, for the same view, a white one: their ratio is the albedo the
// sample saw (no indirect light, so colour = albedo * E / pi on both).
struct FloorPair {
  Frame tiled, white;
  float albedo(int x, int y) const { return tiled.color(x, y).x / white.color(x, y).x; }
};

FloorPair render_floor(const Camera& cam) {
  auto make = [](const Material& m) {
    SceneBuilder b("floor");
    add_quad(b.add_object("floor", b.add_material(m)), V3f(-200, 0, 200),
             V3f(200, 0, 200), V3f(200, 0, -200), V3f(-200, 0, -200), 4, 4);
    b.scene().point_lights.push_back({V3f(3, 40, -5), V3f(4e4f, 4e4f, 4e4f)});
    return b.finish();
  };
  Material white;
  white.diffuse = V3f(1, 1, 1);
  TraceOptions options;
  options.indirect_rays = 0;
  options.threads = 2;
  FloorPair out{Frame(0, cam), Frame(0, cam)};
  const Scene tiled_scene = make(tiles()), white_scene = make(white);
  Tracer(tiled_scene, options).trace(out.tiled);
  Tracer(white_scene, options).trace(out.white);
  return out;
}

TEST(TextureFilter, FarGrazingFloorAtOneSamplePerPixelStaysNearThePatternMean) {
  // 1.5 m above the floor, looking 4 degrees down, turned 30 degrees off the tile axes.
  const double yaw = 30.0 * 3.14159265358979 / 180.0;
  const Imath::V3d eye(0.2, 1.5, 0.1), dir(std::sin(yaw), -0.07, -std::cos(yaw));
  const Camera cam = Camera::look_at(eye, eye + dir, {0, 1, 0}, 50, 160, 120);
  const FloorPair f = render_floor(cam);
  const Material m = tiles();
  const double mean = mean_albedo(m).x, half = 0.5 * (m.diffuse.x - m.pattern_color.x);
  // Far pixels: beyond 4 m a pixel spans half a period across the view and two along it
  // (beyond 12 m, 1.5 and 12). Their deviation from the mean, in units of half the
  // contrast (point samples: exactly 1 everywhere; with the footprints: 3e-3 at 3-7.5 m,
  // 6e-5 at 5-12.5 m, the mean beyond; without them the tracer gives 1 here too).
  double filtered = 0, point = 0;
  int count = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float depth = f.tiled.depth(x, y);
      if (!(depth > 4.0f) || depth > 150.0f) continue;
      const double dev = (f.albedo(x, y) - mean) / half;
      filtered += dev * dev;
      const Imath::V3d p = cam.unproject(x + 0.5, y + 0.5, depth);
      const double pdev =
          (albedo_at(m, V3f(static_cast<float>(p.x), 0.0f, static_cast<float>(p.z))).x -
           mean) /
          half;
      point += pdev * pdev;
      ++count;
    }
  ASSERT_GT(count, 5000);
  filtered /= count;
  point /= count;
  EXPECT_LT(filtered, 0.05)
      << "relative variance of the far floor around the pattern's mean";
  EXPECT_GT(point, 0.99) << "the bound must be one point samples fail";
}

TEST(TextureFilter, TilesSeenInAMirrorAreFilteredByTheRayDifferential) {
  // A horizontal mirror at y = 0 under a tiled ceiling at y = 3 (a cell boundary in y, so
  // the y factor is constant there), seen at a grazing angle: the reflected rays meet the
  // ceiling far away, where the footprint spans many tiles. Tiled against white ceiling:
  // the mirror (no diffuse part) passes 0.9 of the ceiling's radiance in both. Without
  // the differential (point-sampled secondary rays) the variance below is 1.
  auto make = [](const Material& ceiling) {
    SceneBuilder b("mirror");
    Material mirror;
    mirror.kind = MaterialClass::Mirror;
    mirror.diffuse = V3f(0, 0, 0);
    mirror.specular = V3f(0.9f, 0.9f, 0.9f);
    add_quad(b.add_object("mirror", b.add_material(mirror)), V3f(-200, 0, 200),
             V3f(200, 0, 200), V3f(200, 0, -200), V3f(-200, 0, -200), 4, 4);
    add_quad(b.add_object("ceiling", b.add_material(ceiling)), V3f(-200, 3, -200),
             V3f(200, 3, -200), V3f(200, 3, 200), V3f(-200, 3, 200), 4, 4);
    b.scene().point_lights.push_back({V3f(1, 1.5f, -4), V3f(50, 50, 50)});
    return b.finish();
  };
  Material white;
  white.diffuse = V3f(1, 1, 1);
  TraceOptions options;
  options.indirect_rays = 0;
  options.threads = 2;
  const double yaw = 20.0 * 3.14159265358979 / 180.0;
  const Imath::V3d eye(0.1, 0.5, 0.2), dir(std::sin(yaw), -0.12, -std::cos(yaw));
  const Camera cam = Camera::look_at(eye, eye + dir, {0, 1, 0}, 40, 160, 120);
  Frame tiled(0, cam), plain(0, cam);
  const Scene tiled_scene = make(tiles()), white_scene = make(white);
  Tracer(tiled_scene, options).trace(tiled);
  Tracer(white_scene, options).trace(plain);
  const Material m = tiles();
  const double mean = mean_albedo(m).x, half = 0.5 * (m.diffuse.x - m.pattern_color.x);
  double filtered = 0, point = 0;
  int count = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      if (tiled.id(x, y) != 1 || !(plain.color(x, y).x > 0)) continue;
      // The path to the ceiling: to the mirror, then up 3 m along the reflection.
      const Imath::V3d d = cam.ray_direction(x + 0.5, y + 0.5).normalized();
      const Imath::V3d hit = cam.unproject(x + 0.5, y + 0.5, tiled.depth(x, y));
      const double up = 3.0 / -d.y;
      if ((hit - eye).length() + up < 8.0) continue;
      const Imath::V3d q = hit + Imath::V3d(d.x, -d.y, d.z) * up;
      const double dev = (tiled.color(x, y).x / plain.color(x, y).x - mean) / half;
      const double pdev =
          (albedo_at(m, V3f(static_cast<float>(q.x), 3.0f, static_cast<float>(q.z))).x -
           mean) /
          half;
      filtered += dev * dev;
      point += pdev * pdev;
      ++count;
    }
  ASSERT_GT(count, 2000);
  std::printf("  %d mirror pixels: relative variance %.2g (point samples %.2g)\n", count,
              filtered / count, point / count);
  EXPECT_LT(filtered / count, 0.05);
  EXPECT_GT(point / count, 0.99);
}

TEST(TextureFilter, NearFloorKeepsTheTilesAtFullContrast) {
  // 30 cm above the floor, looking straight down: a pixel covers 3.4 mm, a tile 3 cm.
  const Camera cam =
      Camera::look_at({0.013, 0.3, -0.021}, {0.013, 0.0, -0.021}, {0, 0, -1}, 40, 64, 64);
  const FloorPair f = render_floor(cam);
  const Material m = tiles();
  int light = 0, dark = 0, between = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float a = f.albedo(x, y);
      if (std::abs(a - m.diffuse.x) < 1e-3f)
        ++light;
      else if (std::abs(a - m.pattern_color.x) < 1e-3f)
        ++dark;
      else
        ++between;  // pixels whose footprint straddles an edge
    }
  const int all = cam.width * cam.height;
  EXPECT_GT(light, all / 4);
  EXPECT_GT(dark, all / 4);
  // A box of one pixel straddles an edge in 11 % of the rows and of the columns, so about
  // 21 % of the pixels mix the colours; twice that footprint would mix 40 %.
  EXPECT_LT(between, all * 3 / 10);
}

}  // namespace
}  // namespace wt

namespace wt {
namespace {

TEST(TextureFilter, OneSamplePerPixelAgreesWithTheReferenceOnTheAtriumFloor) {
  // A pixel's pattern is filtered as the reference's samples see it (its four rooks, or
  // all sixteen where those differ, each over its own footprint, on the plane the centre
  // sample hits), so on the floor (object 1) one sample per pixel is within what the
  // shading of each sub-sample adds (44.7 and 45.7 dB). With the pattern filtered over
  // the pixel's own footprint instead (issue 6's prefilter) it was 34.5 and 35.7 dB: the
  // two filters alias into different moire where the tiles are near a pixel's size.
  // Point-sampled, the floor was 14 dB from it (frames 0-9 at 320x240), 21 dB after the
  // spatio-temporal filter; with the primary footprints switched off, 13.4 dB here.
  const Scene scene = make_atrium();
  TraceOptions options;
  options.threads = 2;
  const Tracer tracer(scene, options);
  for (int frame : {0, 100}) {
    const Camera cam = atrium_path().pose(frame).camera(160, 120);
    Frame one(frame, cam), ref(frame, cam);
    tracer.trace(one);
    tracer.trace_reference(ref);
    Plane<std::uint8_t> floor(cam.width, cam.height, 0);
    std::size_t pixels = 0;
    for (std::size_t i = 0; i < floor.size(); ++i)
      pixels += floor[i] = ref.id[i] == 1 && one.id[i] == 1;
    ASSERT_GT(pixels, floor.size() / 5);
    const double psnr = display_psnr(ref.color, one.color, &floor);
    std::printf("  frame %d: floor PSNR %.2f dB against the reference\n", frame, psnr);
    EXPECT_GT(psnr, 42.0);
  }
}

}  // namespace
}  // namespace wt
