// Numerically awkward walkthroughs through the whole pipeline (trace, warp, metric,
// filter, output) in hybrid, fixed and trace modes: every plane of every EXR frame must
// be finite, Z may be +inf only where there is no geometry (INTERFACE.md). Scenes and
// paths are generated here; sizes and paths are short so the suite stays within seconds.
#include "io/exr_io.hpp"
#include "tests/reliability/scene_files.hpp"
#include "tests/run_process.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace wt {
namespace {

namespace fs = std::filesystem;
using testing::box_obj;

const char* const kModes[] = {"hybrid", "fixed", "trace"};

// A room 20 x 6 x 20 centred on (cx, cy, cz) with two pillars and a ceiling lamp: most
// views see several surfaces at several depths.
std::string room_obj(double cx, double cy, double cz,
                     const std::string& lamp_material = "lamp") {
  std::ostringstream o;
  o << "mtllib room.mtl\nusemtl wall\n"
    << box_obj(cx - 10, cy - 3, cz - 10, cx + 10, cy + 3, cz + 10, "room", 1);
  o << "usemtl pillar\n"
    << box_obj(cx - 4, cy - 3, cz - 4, cx - 3, cy + 3, cz - 3, "pillar_a", 9);
  o << box_obj(cx + 3, cy - 3, cz + 2, cx + 4, cy + 3, cz + 3, "pillar_b", 17);
  o << "usemtl " << lamp_material << "\n"
    << box_obj(cx - 1, cy + 2.8, cz - 1, cx + 1, cy + 2.95, cz + 1, "lamp", 25);
  return o.str();
}

const char* const kRoomMtl =
    "newmtl wall\nKd 0.7 0.7 0.65\n"
    "newmtl pillar\nKd 0.3 0.4 0.6\nKs 0.5 0.5 0.5\nNs 60\n"
    "newmtl lamp\nKd 0.8 0.8 0.8\nKe 20 20 20\n"
    "newmtl sun\nKd 0.8 0.8 0.8\nKe 1e6 1e6 1e6\n"
    "newmtl white\nKd 0 0 0\nKe 1 1 1\ntwo_sided 1\n";  // seen from inside a box

// "x, y, z" of a point.
std::string xyz(double x, double y, double z) {
  std::ostringstream o;
  o.precision(17);
  o << x << ", " << y << ", " << z;
  return o.str();
}

class Stress : public testing::TempDirTest {
 protected:
  // Renders with each mode into its own folder and checks every frame written.
  void render_all_modes(const std::string& args, int frames, int width, int height,
                        const std::string& extra = "--float") {
    for (const char* mode : kModes) {
      SCOPED_TRACE(mode);
      const fs::path out = dir_ / mode;
      std::vector<std::string> argv = {
          WT_BINARY,
          "render",
          "--quiet",
          "--mode",
          mode,
          "--key-every",
          "4",
          "--size",
          std::to_string(width) + "x" + std::to_string(height),
          "--out",
          (out / "%04d.exr").string()};
      std::istringstream in(args + " " + extra);
      for (std::string w; in >> w;) argv.push_back(w);
      testing::ProcessOptions o;
      o.timeout_seconds = 60;
      const testing::ProcessResult r = testing::run_process(argv, o);
      ASSERT_TRUE(r.exited(0)) << args << "\n" << r.describe();
      int n = 0;
      for (const auto& e : fs::directory_iterator(out)) {
        const ExrImage img = read_exr(e.path().string());
        ASSERT_EQ(img.color.width(), width);
        ASSERT_EQ(img.color.height(), height);
        ASSERT_EQ(img.channels.size(), 6u) << "the flow planes";
        const std::string bad = testing::nonfinite_report(img);
        ASSERT_EQ(bad, "") << e.path();
        check(img);
        ++n;
      }
      EXPECT_EQ(n, frames);
    }
  }
  // A further per-frame check of a case; none by default.
  std::function<void(const ExrImage&)> check = [](const ExrImage&) {};
};

TEST_F(Stress, ASceneTenKilometresFromTheOrigin) {
  const double c = 10000;
  write("room.obj", room_obj(c, 1.5 * c, -c));
  write("room.mtl", kRoomMtl);
  write("p.json", testing::two_key_path(xyz(c - 8, 1.5 * c, -c + 8), xyz(c, 1.5 * c, -c),
                                        xyz(c + 6, 1.5 * c + 1, -c + 7),
                                        xyz(c - 1, 1.5 * c - 1, -c - 2), 11));
  check = [](const ExrImage& img) {
    ASSERT_GT((*img.id)(img.color.width() / 2, img.color.height() / 2), 0u);
  };
  render_all_modes("--scene " + file("room.obj") + " --path " + file("p.json"), 12, 40,
                   30);
}

TEST_F(Stress, ACameraAtRestForAHundredFrames) {
  write("room.obj", room_obj(0, 0, 0));
  write("room.mtl", kRoomMtl);
  write("p.json", testing::two_key_path(xyz(-8, 0, 8), xyz(0, 0, 0), xyz(-8, 0, 8),
                                        xyz(0, 0, 0), 99));
  check = [](const ExrImage& img) {
    // At rest the flow is zero wherever it is valid.
    for (const char* c : {"forward.u", "forward.v", "backward.u", "backward.v"})
      for (std::size_t i = 0; i < img.color.size(); ++i)
        ASSERT_LT(std::abs(img.channels.at(c)[i]), 1e-3f) << c;
  };
  render_all_modes("--scene " + file("room.obj") + " --path " + file("p.json"), 100, 16,
                   12);
}

TEST_F(Stress, AWhipPanOfHundredsOfPixelsPerFrame) {
  write("room.obj", room_obj(0, 0, 0));
  write("room.mtl", kRoomMtl);
  // A full turn in 5 frames at 200x150 and 60 degrees: 72 degrees, 240 pixels per frame.
  std::ostringstream p;
  p << R"({"keys": [)";
  for (int k = 0; k <= 5; ++k) {
    const double a = 2 * std::numbers::pi * k / 5;
    p << (k ? ", " : "") << R"({"frame": )" << k << R"(, "eye": [0, 0, 0], "target": [)"
      << xyz(std::sin(a), 0, -std::cos(a)) << "]}";
  }
  p << "]}";
  write("p.json", p.str());
  float largest = 0;
  check = [&largest](const ExrImage& img) {
    for (std::size_t i = 0; i < img.color.size(); ++i)
      if (img.channels.at("forward.valid")[i] > 0)
        largest = std::max(largest, std::abs(img.channels.at("forward.u")[i]));
  };
  render_all_modes("--scene " + file("room.obj") + " --path " + file("p.json"), 6, 200,
                   150);
  EXPECT_GT(largest, 100.0f) << "the pan moves pixels by hundreds per frame";
}

TEST_F(Stress, NearAndFarDepthsEightOrdersApart) {
  // A 2 mm triangle 1 mm in front of the eye and a wall 100 km away.
  std::ostringstream o;
  o << "v -0.002 -0.002 -0.001\nv 0.001 -0.002 -0.001\nv -0.002 0.0005 -0.001\ng "
       "speck\nf 1 2 3\n";
  o << box_obj(-1e5, -1e5, -1.5e5, 1e5, 1e5, -1e5, "far_wall", 4);
  write("depth.obj", o.str());
  write("p.json", testing::two_key_path(xyz(0, 0, 0), xyz(0, 0, -1),
                                        xyz(0.0002, 0.0001, 0), xyz(0.01, 0, -1), 7));
  float nearest = INFINITY, farthest = 0;
  check = [&](const ExrImage& img) {
    for (std::size_t i = 0; i < img.depth->size(); ++i) {
      nearest = std::min(nearest, (*img.depth)[i]);
      farthest = std::max(farthest, (*img.depth)[i]);
    }
  };
  render_all_modes("--scene " + file("depth.obj") + " --path " + file("p.json"), 8, 48,
                   36);
  EXPECT_LT(nearest, 0.01f);
  EXPECT_GT(farthest, 5e4f);
}

TEST_F(Stress, AnEmitterOfAMillionInViewInFloatAndHalfExr) {
  write("room.obj", room_obj(0, 0, 0, "sun"));
  write("room.mtl", kRoomMtl);
  // Looking up at the lamp.
  write("p.json", testing::two_key_path(xyz(-3, -1, 3), xyz(0, 2.9, 0), xyz(-2, -1, 3),
                                        xyz(0, 2.9, 0), 7));
  float brightest = 0;
  check = [&brightest](const ExrImage& img) {
    for (std::size_t i = 0; i < img.color.size(); ++i)
      brightest = std::max(brightest, img.color[i].x);
  };
  render_all_modes("--scene " + file("room.obj") + " --path " + file("p.json"), 8, 32,
                   24);
  EXPECT_GT(brightest, 1e5f) << "float EXR keeps the emitter's radiance";
  fs::remove_all(dir_ / "hybrid");
  fs::remove_all(dir_ / "fixed");
  fs::remove_all(dir_ / "trace");
  brightest = 0;
  render_all_modes("--scene " + file("room.obj") + " --path " + file("p.json"), 8, 32, 24,
                   "");
  EXPECT_EQ(brightest, 65504.0f) << "half EXR clamps to its largest finite value";
}

TEST_F(Stress, AllBlackFramesOfNothingButBackground) {
  // The only geometry is behind the camera: every pixel is background (black, Z = +inf).
  write("behind.obj", box_obj(-1, -1, 5, 1, 1, 7));
  write("p.json", testing::two_key_path(xyz(0, 0, 0), xyz(0, 0, -1), xyz(0.5, 0, 0),
                                        xyz(0.3, 0, -1), 7));
  check = [](const ExrImage& img) {
    for (std::size_t i = 0; i < img.color.size(); ++i) {
      ASSERT_EQ(img.color[i], V3f(0.0f));
      ASSERT_EQ((*img.id)[i], 0u);
    }
  };
  render_all_modes("--scene " + file("behind.obj") + " --path " + file("p.json"), 8, 24,
                   16);
}

TEST_F(Stress, AllWhiteFramesInsideAnEmitter) {
  write("white.obj", "mtllib room.mtl\nusemtl white\n" + box_obj(-2, -2, -2, 2, 2, 2));
  write("room.mtl", kRoomMtl);
  write("p.json", testing::two_key_path(xyz(0, 0, 0), xyz(0, 0, -1), xyz(0.5, 0.2, 0),
                                        xyz(1, 0, -1), 7));
  check = [](const ExrImage& img) {
    for (std::size_t i = 0; i < img.color.size(); ++i)
      ASSERT_GE(img.color[i].y, 0.99f) << "the emitter's radiance is 1";
  };
  render_all_modes("--scene " + file("white.obj") + " --path " + file("p.json"), 8, 24,
                   16);
}

TEST_F(Stress, OnePixel) { render_all_modes("--scene cornell --frames 0-9", 10, 1, 1); }

TEST_F(Stress, ThreeByTwo) { render_all_modes("--scene cornell --frames 0-9", 10, 3, 2); }

TEST_F(Stress, APrimeSize) {
  render_all_modes("--scene cornell --frames 20-29", 10, 97, 61);
}

}  // namespace
}  // namespace wt
