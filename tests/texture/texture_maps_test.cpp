// Image texture maps: sRGB decoding, the texture-space footprint, filtered lookups
// against brute-force supersampling, a capped cache, unreadable files, and a textured
// OBJ rendered against its analytic texture.
#include "engine/scene/builder.hpp"
#include "engine/stream/derive_frame.hpp"
#include "engine/texture/texture_maps.hpp"
#include "engine/util/error.hpp"
#include "engine/trace/tracer.hpp"
#include "io/obj_reader.hpp"
#include "io/png_io.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace wt {
namespace {

class TextureMapsTest : public testing::TempDirTest {
 protected:
  TextureMapOptions options(std::size_t cache_bytes = std::size_t{64} << 20) const {
    TextureMapOptions o;
    o.cache_folder = file("cache");
    o.cache_bytes = cache_bytes;
    o.threads = 1;
    return o;
  }
  // A PNG of width x height texels, texel (x, y) (y = 0: the image's top row) of linear
  // colour f(x, y).
  template <class F>
  std::string png(const std::string& name, int width, int height, F f) const {
    Plane<V3f> img(width, height);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) img(x, y) = f(x, y);
    write_png(file(name), img);
    return file(name);
  }
};

TEST(SrgbDecoding, MatchesTheStandardsPieces) {
  EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgb_to_linear(0.04f), 0.04f / 12.92f, 1e-7f);  // the linear toe
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.21404f, 1e-4f);
  EXPECT_EQ(srgb_to_linear(std::nanf("")), 0.0f);
}

TEST_F(TextureMapsTest, TexelCentresGiveTheLinearColoursWrittenTopRowAtVOne) {
  auto colour = [](int x, int y) {
    return V3f(0.05f + 0.2f * static_cast<float>(x), 0.1f + 0.25f * static_cast<float>(y),
               0.5f);
  };
  const std::string f = png("grid.png", 4, 4, colour);
  const TextureMaps maps({f}, options());
  ASSERT_TRUE(maps.loaded(0));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      // OBJ's v is up: the image's row y is at v = 1 - (y + 0.5) / 4.
      TextureCoordinates at;
      at.uv = V2f((static_cast<float>(x) + 0.5f) / 4, 1.0f - (static_cast<float>(y) + 0.5f) / 4);
      const V3f got = maps.lookup(0, at), want = colour(x, y);
      for (int c = 0; c < 3; ++c)  // 8-bit sRGB steps and half floats: under 1.5 %
        EXPECT_NEAR(got[c], want[c], 0.015f * want[c] + 1e-3f) << x << "," << y << " c" << c;
    }
  // Repeating: one period on, the same texel.
  TextureCoordinates a, b;
  a.uv = V2f(0.125f, 0.375f);
  b.uv = V2f(2.125f, -0.625f);
  EXPECT_EQ(maps.lookup(0, a), maps.lookup(0, b));
  // The mean is the coarsest level's: the texels' mean.
  V3f mean(0, 0, 0);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) mean += colour(x, y) / 16.0f;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(maps.mean(0)[c], mean[c], 0.01f * mean[c]);
}

TEST(TextureCoordinates, MapTheFootprintThroughTheTrianglesAffineMap) {
  Mesh m;
  m.positions = {V3f(0, 0, 0), V3f(2, 0, 0), V3f(0, 0, 4)};
  m.normals.assign(3, V3f(0, 1, 0));
  m.indices = {0, 1, 2};
  m.texcoords = {V2f(0, 0), V2f(1, 0), V2f(0, 2)};  // u = x / 2, v = z / 2
  Footprint f;
  f.dpdx = V3f(0.2f, 0, 0.1f);
  f.dpdy = V3f(-0.4f, 0.0f, 0.6f);
  const TextureCoordinates t = texture_coordinates(m, 0, 0.25f, 0.5f, f);
  EXPECT_NEAR(t.uv.x, 0.25f, 1e-6f);
  EXPECT_NEAR(t.uv.y, 1.0f, 1e-6f);
  EXPECT_NEAR(t.duv_dx.x, 0.1f, 1e-6f);
  EXPECT_NEAR(t.duv_dx.y, 0.05f, 1e-6f);
  EXPECT_NEAR(t.duv_dy.x, -0.2f, 1e-6f);
  EXPECT_NEAR(t.duv_dy.y, 0.3f, 1e-6f);
  // A move off the plane (along its normal) does not move in texture space.
  f.dpdx = V3f(0, 1, 0);
  EXPECT_NEAR(texture_coordinates(m, 0, 0.2f, 0.2f, f).duv_dx.length(), 0.0f, 1e-6f);
  // Collapsed texture coordinates or a degenerate triangle: a point lookup, finite.
  m.positions[2] = V3f(4, 0, 0);
  const TextureCoordinates d = texture_coordinates(m, 0, 0.2f, 0.2f, f);
  EXPECT_EQ(d.duv_dx, V2f(0, 0));
  EXPECT_EQ(d.duv_dy, V2f(0, 0));
}

// Columns one texel wide alternating dark and light: a footprint of many texels must
// read the mean (as the box average of point samples over it does), where a point
// lookup reads one column (an alias of the full contrast).
TEST_F(TextureMapsTest, FootprintFilteringMatchesBruteForceSupersampling) {
  const int n = 256;
  const std::string f = png("stripes.png", n, n, [](int x, int) {
    return (x & 1) ? V3f(0.8f, 0.8f, 0.8f) : V3f(0.05f, 0.05f, 0.05f);
  });
  const TextureMaps maps({f}, options());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(0.0f, 1.0f), angle(0.0f, 6.2831853f),
      texels(3.0f, 24.0f), stretch(1.0f, 3.0f);
  double filtered_error = 0, point_error = 0;
  const int cases = 60;
  for (int i = 0; i < cases; ++i) {
    TextureCoordinates at;
    at.uv = V2f(pos(rng), pos(rng));
    const float a = angle(rng), w = texels(rng) / n, s = stretch(rng);
    at.duv_dx = V2f(std::cos(a), std::sin(a)) * w;
    at.duv_dy = V2f(-std::sin(a), std::cos(a)) * (w * s);
    // The box mean over the parallelogram: 64 x 64 point lookups (zero footprints).
    double brute = 0;
    const int k = 64;
    for (int sy = 0; sy < k; ++sy)
      for (int sx = 0; sx < k; ++sx) {
        TextureCoordinates p;
        const float fx = (static_cast<float>(sx) + 0.5f) / k - 0.5f,
                    fy = (static_cast<float>(sy) + 0.5f) / k - 0.5f;
        p.uv = at.uv + at.duv_dx * fx + at.duv_dy * fy;
        brute += maps.lookup(0, p).x;
      }
    brute /= k * k;
    TextureCoordinates point;
    point.uv = at.uv;
    filtered_error += std::abs(maps.lookup(0, at).x - brute);
    point_error += std::abs(maps.lookup(0, point).x - brute);
  }
  filtered_error /= cases;
  point_error /= cases;
  std::printf("mean |lookup - box mean|: filtered %.4f, point %.4f\n", filtered_error,
              point_error);
  EXPECT_LT(filtered_error, 0.03);  // of a contrast of 0.75
  EXPECT_GT(point_error, 0.15);     // what the filter saves
}

TEST_F(TextureMapsTest, ACacheSmallerThanTheTexturesGivesTheSameValues) {
  std::mt19937 noise(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = 1024;  // 6 MiB of half floats at its finest level, 8 with its MIP levels
  const std::string f = png("noise.png", n, n, [&](int, int) {
    return V3f(u(noise), u(noise), u(noise));
  });
  auto lookups = [](const TextureMaps& maps, std::size_t* peak) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> pos(-2.0f, 2.0f), w(0.0f, 0.02f);
    std::vector<V3f> out;
    for (int i = 0; i < 4000; ++i) {
      TextureCoordinates at;
      at.uv = V2f(pos(rng), pos(rng));
      at.duv_dx = V2f(w(rng), 0.3f * w(rng));
      at.duv_dy = V2f(-0.2f * w(rng), w(rng));
      out.push_back(maps.lookup(0, at));
      *peak = std::max(*peak, maps.cache_bytes_in_use());
    }
    return out;
  };
  // One after the other: the cache is the process's, its cap set by each.
  std::size_t small_peak = 0, large_peak = 0;
  std::vector<V3f> small_values, large_values;
  {
    const TextureMaps small({f}, options(std::size_t{1} << 20));
    ASSERT_GT(small.converted_bytes(), std::size_t{4} << 20);
    small_values = lookups(small, &small_peak);
  }
  {
    const TextureMaps large({f}, options(std::size_t{256} << 20));
    large_values = lookups(large, &large_peak);
  }
  std::printf("tile cache in use at most: %.2f MiB capped at 1 MiB, %.2f MiB at 256\n",
              static_cast<double>(small_peak) / (1 << 20),
              static_cast<double>(large_peak) / (1 << 20));
  EXPECT_LE(small_peak, std::size_t{3} << 19) << "the cap holds (within a tile or two)";
  EXPECT_GT(large_peak, std::size_t{4} << 20) << "the textures are larger than the cap";
  ASSERT_EQ(small_values.size(), large_values.size());
  for (std::size_t i = 0; i < small_values.size(); ++i)
    ASSERT_EQ(small_values[i], large_values[i]) << "lookup " << i;
}

TEST_F(TextureMapsTest, ACacheFolderThatCannotBeWrittenIsNamed) {
  const std::string f = png("one.png", 2, 2, [](int, int) { return V3f(0.5f, 0.5f, 0.5f); });
  TextureMapOptions o = options();
  o.cache_folder = "/proc/wt_no_such_folder";
  try {
    const TextureMaps maps({f}, o);
    FAIL() << "no error for an unwritable cache folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'/proc/wt_no_such_folder' cannot be written"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(TextureMapsTest, AnUnreadableImageLooksUpWhiteAndSaysSo) {
  const std::string bad = write("broken.png", "not an image at all");
  ::testing::internal::CaptureStderr();
  const TextureMaps maps({bad, file("absent.png")}, options());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(maps.loaded(0));
  EXPECT_FALSE(maps.loaded(1));
  EXPECT_NE(err.find("broken.png' cannot be read"), std::string::npos) << err;
  EXPECT_NE(err.find("absent.png' cannot be read"), std::string::npos) << err;
  EXPECT_EQ(maps.lookup(0, {}), V3f(1, 1, 1));
}

// A wall of four coloured quarters, read from an OBJ with vt and map_Kd, traced
// head-on: each quarter's pixels are the radiance of the same wall untextured with
// Kd = that quarter's colour (the map multiplies Kd; the light does not change).
TEST_F(TextureMapsTest, ATexturedObjRendersItsAnalyticTexture) {
  const V3f quarter[4] = {V3f(0.8f, 0.1f, 0.1f), V3f(0.1f, 0.7f, 0.2f),
                          V3f(0.2f, 0.2f, 0.9f), V3f(0.9f, 0.9f, 0.3f)};
  png("quarters.png", 64, 64, [&](int x, int y) { return quarter[(y / 32) * 2 + x / 32]; });
  write("wall.mtl", "newmtl wall\nKd 0.5 1 1\nmap_Kd -bm 1 quarters.png\n");
  write("wall.obj",
        "mtllib wall.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl wall\nf 1/1 2/2 3/3 4/4\n");
  ObjOptions oo;
  oo.light = SceneLight::Scene;
  Scene textured = read_obj(file("wall.obj"), oo);
  ASSERT_EQ(textured.texture_files.size(), 1u);
  textured.point_lights.push_back({V3f(0, 0, 3), V3f(20, 20, 20)});
  TraceOptions topt;
  topt.indirect_rays = 0;
  topt.threads = 1;
  ::setenv("WALKTHROUGH_TEXTURE_CACHE", file("cache").c_str(), 1);
  const Tracer tracer(textured, topt);
  Frame f(0, Camera::look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 60, 64, 64));
  tracer.trace(f);
  // Kd as the reader made it (an albedo of 1 is capped at 0.95: obj_reader.cpp).
  const V3f kd = textured.materials[0].diffuse;
  EXPECT_NEAR(kd.x / kd.y, 0.5f, 1e-6f);
  // The same wall without its map, Kd = 1: its radiance is the light alone.
  Scene plain = textured;
  plain.texture_files.clear();
  plain.materials[0].diffuse_map = -1;
  plain.materials[0].diffuse = V3f(1, 1, 1);
  const Tracer plain_tracer(plain, topt);
  Frame g(0, f.camera);
  plain_tracer.trace(g);
  int checked = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const Imath::V3d p = f.camera.unproject(x + 0.5, y + 0.5, f.depth(x, y));
      // Away from the quarters' borders (the filter blends across them).
      if (std::abs(p.x) < 0.12 || std::abs(p.y) < 0.12 || std::abs(p.x) > 0.95 ||
          std::abs(p.y) > 0.95)
        continue;
      const int q = (p.y > 0 ? 0 : 2) + (p.x > 0 ? 1 : 0);  // the image's top is v = 1
      const V3f want = kd * quarter[q] * g.color(x, y);
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(f.color(x, y)[c], want[c], 0.02f * want[c] + 1e-4f)
            << x << "," << y << " c" << c;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
}

// A derived frame re-textures image maps at its own pixels (a primary ray finds the
// texture coordinates): a wall of noise near one texel per pixel, derived between two
// keyframes, keeps the trace's contrast and values. Warping its colour instead resamples
// the noise and blurs it (measured when this test was written: 0.83 of the trace's
// contrast and a mean error of 10.6 %; re-textured 1.000 and 0.00 %).
TEST_F(TextureMapsTest, DerivedFramesReTextureImageMapsAsTheTraceDoes) {
  std::mt19937 noise(2);
  std::uniform_real_distribution<float> u(0.05f, 0.95f);
  png("noise.png", 128, 128, [&](int, int) {
    const float g = u(noise);
    return V3f(g, g, g);
  });
  write("wall.mtl", "newmtl wall\nKd 0.9 0.9 0.9\nmap_Kd noise.png\n");
  write("wall.obj",
        "mtllib wall.mtl\nv -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\n"
        "vt 0 0\nvt 1.5 0\nvt 1.5 1.5\nvt 0 1.5\nusemtl wall\nf 1/1 2/2 3/3 4/4\n");
  ObjOptions oo;
  oo.light = SceneLight::Scene;
  Scene scene = read_obj(file("wall.obj"), oo);
  scene.point_lights.push_back({V3f(0.3f, 0.5f, 3), V3f(30, 30, 30)});
  TraceOptions topt;
  topt.indirect_rays = 0;
  ::setenv("WALKTHROUGH_TEXTURE_CACHE", file("cache").c_str(), 1);
  const Tracer tracer(scene, topt);
  const int w = 160, h = 120;
  auto camera = [&](double x) {
    return Camera::look_at({x, 0.1, 3}, {x * 0.5, 0, 0}, {0, 1, 0}, 50, w, h);
  };
  Frame a(0, camera(-0.3)), b(10, camera(0.3));
  tracer.trace(a);
  tracer.trace(b);
  Frame traced(3, camera(-0.12));
  tracer.trace(traced);
  DeriveStats stats;
  const Frame derived = derive_frame(3, traced.camera, a, b, tracer, DeriveOptions{}, &stats);
  double mean_t = 0, mean_d = 0, err = 0;
  int n = 0;
  for (std::size_t i = 0; i < derived.color.size(); ++i) {
    if (derived.traced[i] || traced.id[i] != 1 || derived.id[i] != 1) continue;
    mean_t += traced.color[i].x;
    mean_d += derived.color[i].x;
    err += std::abs(derived.color[i].x - traced.color[i].x);
    ++n;
  }
  ASSERT_GT(n, w * h / 2);
  mean_t /= n;
  mean_d /= n;
  double var_t = 0, var_d = 0;
  for (std::size_t i = 0; i < derived.color.size(); ++i) {
    if (derived.traced[i] || traced.id[i] != 1 || derived.id[i] != 1) continue;
    var_t += std::pow(traced.color[i].x - mean_t, 2);
    var_d += std::pow(derived.color[i].x - mean_d, 2);
  }
  const double contrast = std::sqrt(var_d / var_t);
  std::printf("derived against the trace: contrast %.3f, mean abs error %.2f %% of the mean\n",
              contrast, 100 * err / n / mean_t);
  EXPECT_NEAR(contrast, 1.0, 0.05);
  EXPECT_LT(err / n, 0.02 * mean_t);
}

}  // namespace
}  // namespace wt
