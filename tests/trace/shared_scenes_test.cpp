// The scenes in ../shared render: the Cornell box with a mirror and a glass sphere, and
// the conference room (331k triangles, unzipped by the test).
#include "engine/scene/camera_path.hpp"
#include "engine/trace/tracer.hpp"
#include "io/obj_reader.hpp"
#include "tests/shared_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace wt {
namespace {

namespace fs = std::filesystem;

struct FrameSummary {
  std::size_t pixels = 0, geometry = 0, by_class[5] = {};
  double mean_luminance = 0;
  bool finite = true;
};

FrameSummary summarise(const Frame& f) {
  FrameSummary s;
  s.pixels = f.color.size();
  for (std::size_t i = 0; i < f.color.size(); ++i) {
    const V3f c = f.color[i];
    s.finite &= std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) &&
                c.x >= 0 && c.y >= 0 && c.z >= 0;
    s.finite &= std::isfinite(f.depth[i]) ||
                (std::isinf(f.depth[i]) && f.depth[i] > 0 && f.id[i] == 0);
    if (f.id[i] != 0) {
      ++s.geometry;
      ++s.by_class[f.material[i]];
    }
    s.mean_luminance += (0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z) /
                        static_cast<double>(f.color.size());
  }
  return s;
}

TEST(SharedScenes, CornellBoxWithMirrorAndGlassSpheresRenders) {
  WT_REQUIRE_SHARED(obj, "scenes/cornell-box/CornellBox-Sphere.obj");
  Scene scene = read_obj(obj.string(), ObjOptions{});
  add_default_lights(scene);
  const Tracer tracer(scene, TraceOptions{});
  const CameraPath path = default_path(scene.bounds(), {0, 1, 0});
  Frame f(0, path.pose(0).camera(128, 96));
  tracer.trace(f);
  const FrameSummary s = summarise(f);
  EXPECT_TRUE(s.finite);
  EXPECT_GT(s.geometry, s.pixels * 9 / 10) << "the default path looks into the box";
  EXPECT_GT(s.by_class[static_cast<int>(MaterialClass::Mirror)], 50u)
      << "the mirror sphere is in view";
  EXPECT_GT(s.by_class[static_cast<int>(MaterialClass::Glass)], 50u)
      << "the glass sphere is in view";
  EXPECT_GT(s.mean_luminance, 0.02);
  EXPECT_LT(s.mean_luminance, 2.0);
  // Reflections: the mirror sphere's pixels are not black (it reflects the lit box).
  double mirror_light = 0;
  for (std::size_t i = 0; i < f.color.size(); ++i)
    if (f.material[i] == static_cast<std::uint8_t>(MaterialClass::Mirror))
      mirror_light += f.color[i].x + f.color[i].y;
  EXPECT_GT(mirror_light, 1.0);
}

TEST(SharedScenes, ConferenceRoomRendersAtScale0003) {
  WT_REQUIRE_SHARED(zip, "scenes/conference.zip");
  const fs::path dir =
      fs::temp_directory_path() / ("wt_conference_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string unzip =
      "cd '" + dir.string() + "' && cmake -E tar xf '" + fs::absolute(zip).string() + "'";
  ASSERT_EQ(std::system(unzip.c_str()), 0);
  Scene scene = read_obj((dir / "conference.obj").string(), ObjOptions{0.003, UpAxis::Y});
  fs::remove_all(dir);
  EXPECT_GT(scene.triangle_count(), 330000u);
  const Imath::Box3f b = scene.bounds();
  EXPECT_NEAR(b.size().x, 8.1, 0.2) << "metres after --scale 0.003";
  EXPECT_FALSE(scene.has_emitters());
  add_default_lights(scene);
  const Tracer tracer(scene, TraceOptions{});
  Frame f(0, default_path(b, {0, 1, 0}).pose(0).camera(80, 60));
  tracer.trace(f);
  const FrameSummary s = summarise(f);
  EXPECT_TRUE(s.finite);
  EXPECT_EQ(s.geometry, s.pixels) << "inside a closed room every pixel sees geometry";
  EXPECT_GT(s.by_class[static_cast<int>(MaterialClass::Diffuse)], s.pixels / 2)
      << "a mostly diffuse scene";
  EXPECT_GT(s.mean_luminance, 0.02);
  EXPECT_LT(s.mean_luminance, 2.0);
}

}  // namespace
}  // namespace wt
