// EXR and PNG round trips, output patterns, and files that appear only when whole.
#include "engine/frame/display.hpp"
#include "engine/util/error.hpp"
#include "io/atomic_file.hpp"
#include "io/exr_io.hpp"
#include "io/output_pattern.hpp"
#include "io/png_io.hpp"

#include <gtest/gtest.h>

#include "tests/temp_dir.hpp"

#include <Imath/half.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace wt {
namespace {

namespace fs = std::filesystem;

class ImageIo : public wt::testing::TempDirTest {
 protected:
  static Frame test_frame(int w, int h) {
    Frame f(7, Camera::look_at({1, 2, 3}, {0, 1, 0}, {0, 1, 0}, 45, w, h));
    for (int y = 0; y < h; ++y)
      for (int xi = 0; xi < w; ++xi) {
        const int x = xi;
        const float fx = static_cast<float>(x), fy = static_cast<float>(y);
        f.color(x, y) =
            V3f(0.01f * fx, 0.02f * fy, x == y ? 1000.0f : 0.25f);  // HDR included
        f.depth(x, y) = (x + y) % 4 == 0 ? std::numeric_limits<float>::infinity()
                                         : 0.5f + 0.1f * fx + 1e-3f * fy;
        f.id(x, y) = (x + y) % 4 == 0 ? 0u : 4000000000u - static_cast<unsigned>(x);
      }
    return f;
  }
};

TEST_F(ImageIo, ExrRoundTripKeepsDepthIdExtraChannelsAndCamera) {
  const Frame f = test_frame(13, 7);
  Plane<float> flow(13, 7, -2.5f);
  ExrWriteOptions o;
  o.extra["forward.u"] = &flow;
  write_exr(file("a.exr"), f, o);
  const ExrImage img = read_exr(file("a.exr"));
  ASSERT_EQ(img.color.width(), 13);
  ASSERT_TRUE(img.depth && img.id && img.camera);
  for (std::size_t i = 0; i < f.color.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(img.color[i][c], static_cast<float>(half(f.color[i][c])));
    EXPECT_EQ((*img.depth)[i], f.depth[i]);  // float, exact, +inf kept
    EXPECT_EQ((*img.id)[i], f.id[i]);
  }
  EXPECT_EQ(img.channels.at("forward.u")(3, 3), -2.5f);
  EXPECT_EQ(img.camera->eye, f.camera.eye);
  EXPECT_EQ(img.camera->focal, f.camera.focal);
  EXPECT_EQ(img.camera->rotation, f.camera.rotation);
}

TEST_F(ImageIo, ExrFloatColourIsExact) {
  const Frame f = test_frame(5, 4);
  ExrWriteOptions o;
  o.float_color = true;
  write_exr(file("f.exr"), f, o);
  const ExrImage img = read_exr(file("f.exr"));
  for (std::size_t i = 0; i < f.color.size(); ++i) EXPECT_EQ(img.color[i], f.color[i]);
}

TEST_F(ImageIo, TruncatedOrForeignExrIsRefusedNamingTheFile) {
  write_exr(file("t.exr"), test_frame(64, 64));
  const auto size = fs::file_size(file("t.exr"));
  fs::resize_file(file("t.exr"), size / 2);
  try {
    read_exr(file("t.exr"));
    FAIL() << "a truncated EXR was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.exr"), std::string::npos);
  }
  std::ofstream(file("x.exr")) << "not an exr";
  EXPECT_THROW(read_exr(file("x.exr")), Error);
  EXPECT_THROW(read_exr(file("missing.exr")), Error);
}

TEST_F(ImageIo, Png8And16RoundTripThroughTheDisplayModel) {
  const Frame f = test_frame(9, 11);
  for (int bits : {8, 16}) {
    PngWriteOptions o;
    o.bits = bits;
    const std::string name = file("p" + std::to_string(bits) + ".png");
    write_png(name, f.color, o);
    const Plane<V3f> back = read_png(name);
    ASSERT_EQ(back.width(), 9);
    ASSERT_EQ(back.height(), 11);
    const float step = bits == 8 ? 1.0f / 255.0f : 1.0f / 65535.0f;
    for (std::size_t i = 0; i < back.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const float shown = display_value(f.color[i][c], 1.0f);  // HDR clamps to 1
        EXPECT_NEAR(srgb_encode(back[i][c]), srgb_encode(shown), 0.51f * step + 1e-6f);
      }
  }
}

TEST_F(ImageIo, CorruptPngIsRefused) {
  write_png(file("c.png"), test_frame(32, 32).color);
  fs::resize_file(file("c.png"), 60);
  EXPECT_THROW(read_png(file("c.png")), Error);
  std::ofstream(file("n.png")) << "garbage that is not a png";
  EXPECT_THROW(read_png(file("n.png")), Error);
}

TEST_F(ImageIo, FailedWriteLeavesNoFileUnderTheFinalName) {
  EXPECT_THROW(write_atomically(file("half.exr"),
                                [](const std::string& tmp) {
                                  std::ofstream(tmp) << "partial";
                                  throw std::runtime_error("disk full");
                                }),
               Error);
  EXPECT_FALSE(fs::exists(file("half.exr")));
  for (const auto& entry : fs::directory_iterator(dir_))
    ADD_FAILURE() << "left behind: " << entry.path();
}

TEST(OutputPattern, ExpandsPrintfAndHashFields) {
  EXPECT_EQ(OutputPattern("out/%04d.exr").path(7), "out/0007.exr");
  EXPECT_EQ(OutputPattern("f_####.png").path(12345), "f_12345.png");
  EXPECT_EQ(OutputPattern("f_%d.PNG").format(), ImageFormat::Png);
  EXPECT_EQ(OutputPattern("a/b/%06d.exr").format(), ImageFormat::Exr);
}

// The frame number is the file name's: folders may hold # and % as they are.
TEST(OutputPattern, FoldersMayHoldHashesAndPercents) {
  EXPECT_EQ(OutputPattern("take#2/%04d.png").path(7), "take#2/0007.png");
  EXPECT_EQ(OutputPattern("take#2/f####.exr").path(7), "take#2/f0007.exr");
  EXPECT_EQ(OutputPattern("100%/b#/%03d.png").path(5), "100%/b#/005.png");
  EXPECT_EQ(OutputPattern("a%04d/##.png").path(3), "a%04d/03.png");
  EXPECT_THROW(OutputPattern("take#2/frame.png"), UsageError);  // none in the name
  EXPECT_THROW(OutputPattern("%04d/frame.png"), UsageError);
}

TEST(OutputPattern, RefusesPatternsWithoutOneFrameNumberOrAKnownExtension) {
  EXPECT_THROW(OutputPattern("out/frame.exr"), Error);
  EXPECT_THROW(OutputPattern("out/%04d_%04d.exr"), Error);
  EXPECT_THROW(OutputPattern("out/##_%04d.exr"), Error);
  EXPECT_THROW(OutputPattern("out/%04d.jpg"), Error);
  EXPECT_THROW(OutputPattern("out/%04d"), Error);
}

}  // namespace
}  // namespace wt
