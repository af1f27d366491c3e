// The scene's indirect light kept between runs (engine/trace/light_cache.hpp,
// io/light_cache_folder.hpp): a tracer built from the kept values renders the same bits
// as one that gathered them; a file that is missing, cut short, damaged, of another key
// or of another scene is not used (the light is computed again and the file rewritten);
// a folder that cannot be written renders all the same; the key follows what the light
// depends on.
#include "io/light_cache_folder.hpp"

#include "engine/scene/builtin_scenes.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/util/error.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

namespace wt {
namespace {

namespace fs = std::filesystem;
using LightCacheFolderTest = testing::TempDirTest;

Frame render(const Scene& scene, LightCache* cache, std::string* report = nullptr) {
  TraceOptions o;
  o.threads = 2;
  o.light_cache = cache;
  Tracer tracer(scene, o);
  if (report) *report = tracer.light_cache_report();
  Frame f(0, cornell_path().pose(0).camera(24, 24));
  tracer.trace(f);
  return f;
}

bool same_bits(const Frame& a, const Frame& b) {
  return a.color.size() == b.color.size() &&
         std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(V3f)) == 0;
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST_F(LightCacheFolderTest, KeptLightRendersTheSameBitsAsGatheredLight) {
  const Scene scene = make_cornell_box();
  const Frame gathered = render(scene, nullptr);
  LightCacheFolder cache(file("cache"));
  std::string report;
  const Frame first = render(scene, &cache, &report);
  EXPECT_EQ(report.rfind("computed, kept in " + file("cache"), 0), 0u) << report;
  const Frame second = render(scene, &cache, &report);
  EXPECT_EQ(report.rfind("loaded from " + file("cache"), 0), 0u) << report;
  EXPECT_TRUE(same_bits(gathered, first));
  EXPECT_TRUE(same_bits(gathered, second));
  // One file, whose values are the gather's.
  int files = 0;
  for (const auto& e : fs::directory_iterator(file("cache"))) {
    ++files;
    EXPECT_EQ(e.path().filename().string().rfind("light-", 0), 0u);
  }
  EXPECT_EQ(files, 1);
}

TEST_F(LightCacheFolderTest, AFileThatCannotBeTrustedIsComputedAgainAndRewritten) {
  const Scene scene = make_cornell_box();
  const Frame gathered = render(scene, nullptr);
  LightCacheFolder cache(file("cache"));
  render(scene, &cache);
  const std::uint64_t key = light_cache_key(scene, TraceOptions{}.indirect_rays, nullptr);
  const std::string path = cache.where(key);
  const std::string good = bytes_of(path);
  ASSERT_GT(good.size(), 64u);
  auto damaged = [&](std::string bytes, const std::string& why) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    std::string report;
    const Frame f = render(scene, &cache, &report);
    EXPECT_NE(report.find(why), std::string::npos) << report;
    EXPECT_NE(report.find("computed, kept in"), std::string::npos) << report;
    EXPECT_TRUE(same_bits(gathered, f)) << why;
    EXPECT_EQ(bytes_of(path), good) << "rewritten whole: " << why;
  };
  damaged(good.substr(0, good.size() / 2), "is cut short");
  damaged(good.substr(0, 20), "is cut short");
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  damaged(flipped, "is damaged");
  damaged(good + "x", "is damaged");
  damaged("not a cache", "is not a light cache file");
  std::string other_key = good;
  other_key[8] ^= 1;  // the key follows the magic
  damaged(other_key, "holds another key");
  // A count that would ask for more than the file holds is refused before allocating.
  std::string huge = good;
  for (int k = 0; k < 8; ++k) huge[32 + k] = '\xff';  // the object count
  damaged(huge, "is cut short");
}

TEST_F(LightCacheFolderTest, ValuesOfAnotherSceneDoNotFitAndAreNotUsed) {
  const Scene scene = make_cornell_box();
  Scene other = scene;
  other.objects.pop_back();
  IndirectLight::Values v;
  {
    TraceOptions o;
    o.threads = 2;
    v = Tracer(other, o).indirect_light().values();
  }
  EXPECT_THROW(IndirectLight light(scene, v), Error);
  // Kept under this scene's key (as a file of another build or a hash collision would
  // be): refused, computed again.
  LightCacheFolder cache(file("cache"));
  std::string problem;
  const std::uint64_t key = light_cache_key(scene, TraceOptions{}.indirect_rays, nullptr);
  ASSERT_TRUE(cache.store(key, v, problem)) << problem;
  std::string report;
  const Frame f = render(scene, &cache, &report);
  EXPECT_NE(report.find("does not fit the scene"), std::string::npos) << report;
  EXPECT_TRUE(same_bits(render(scene, nullptr), f));
  // Values that are not numbers do not fit either.
  IndirectLight::Values nan = Tracer(scene, TraceOptions{}).indirect_light().values();
  nan.values[0][0].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(IndirectLight light(scene, nan), Error);
}

TEST_F(LightCacheFolderTest, AFolderThatCannotBeWrittenRendersAllTheSame) {
  const Scene scene = make_cornell_box();
  write("plain", "a file where the folder should be");
  LightCacheFolder cache(file("plain") + "/cache");
  std::string report;
  const Frame f = render(scene, &cache, &report);
  EXPECT_NE(report.find("computed, not kept"), std::string::npos) << report;
  EXPECT_NE(report.find(file("plain")), std::string::npos) << report;
  EXPECT_TRUE(same_bits(render(scene, nullptr), f));
}

TEST(LightCacheKey, FollowsTheGeometryTheMaterialsTheLightsAndTheRays) {
  const Scene scene = make_cornell_box();
  const std::uint64_t key = light_cache_key(scene, 64, nullptr);
  EXPECT_EQ(key, light_cache_key(make_cornell_box(), 64, nullptr));
  EXPECT_NE(key, light_cache_key(scene, 32, nullptr));
  Scene moved = scene;
  moved.objects[1].positions[0].x += 1e-3f;
  EXPECT_NE(key, light_cache_key(moved, 64, nullptr));
  Scene recoloured = scene;
  recoloured.materials[0].diffuse.y *= 0.5f;
  EXPECT_NE(key, light_cache_key(recoloured, 64, nullptr));
  Scene brighter = scene;
  for (Material& m : brighter.materials) m.emission *= 2.0f;
  EXPECT_NE(key, light_cache_key(brighter, 64, nullptr));
  Scene lamp = scene;
  lamp.point_lights.push_back({{278, 500, 278}, {10, 10, 10}});
  EXPECT_NE(key, light_cache_key(lamp, 64, nullptr));
  // The name is not what the light depends on.
  Scene renamed = scene;
  renamed.name = "another name";
  EXPECT_EQ(key, light_cache_key(renamed, 64, nullptr));
}

}  // namespace
}  // namespace wt
