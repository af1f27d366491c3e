// Highlights and thin features keep their size and energy (issue 16): a 1-px emissive
// line and a 1.5-px bright lamp over black, the camera sliding sideways, rendered with
// the defaults users run (trace and hybrid, coverage antialiasing) and against the
// reference (adaptive supersampling) of the same cameras. Each feature's integrated
// energy stays within 5 % of the reference's and its width within 1 px.
#include "engine/run/render_run.hpp"
#include "tests/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace wt {
namespace {

// A quad at depth z facing the camera (which looks down +z), one OBJ group.
std::string quad(double x0, double x1, double y0, double y1, double z, int first,
                 const std::string& group, const std::string& material) {
  std::ostringstream o;
  o.precision(17);
  o << "v " << x0 << ' ' << y0 << ' ' << z << "\nv " << x1 << ' ' << y0 << ' ' << z
    << "\nv " << x1 << ' ' << y1 << ' ' << z << "\nv " << x0 << ' ' << y1 << ' ' << z
    << "\ng " << group << "\nusemtl " << material << "\nf " << first << ' ' << first + 3
    << ' ' << first + 2 << ' ' << first + 1 << '\n';
  return o.str();
}

struct Feature {
  double energy = 0;  // summed luminance
  double width = 0;   // mean over rows of the columns at half the row's maximum or more
};

// The feature in columns [x0, x1) and rows [y0, y1) of a frame.
Feature measure(const Plane<V3f>& c, int x0, int x1, int y0, int y1) {
  Feature f;
  int rows = 0;
  for (int y = y0; y < y1; ++y) {
    float peak = 0;
    for (int x = x0; x < x1; ++x) peak = std::max(peak, luminance(c(x, y)));
    if (!(peak > 0)) continue;
    int wide = 0;
    for (int x = x0; x < x1; ++x) {
      const float l = luminance(c(x, y));
      f.energy += l;
      wide += l >= 0.5f * peak ? 1 : 0;
    }
    f.width += wide;
    ++rows;
  }
  if (rows) f.width /= rows;
  return f;
}

class ThinFeatures : public testing::TempDirTest {
 protected:
  static constexpr int kW = 96, kH = 72, kFrames = 13;
  void SetUp() override {
    TempDirTest::SetUp();
    // At depth 4 a pixel is 4 / focal = 0.064 m wide (60 degrees over 72 rows).
    const double px = 4.0 / (0.5 * kH / std::tan(30.0 * 3.14159265358979323846 / 180.0));
    std::string obj = "mtllib s.mtl\n";
    obj += quad(-0.6, -0.6 + px, -0.5, 0.5, 4.0, 1, "line", "line");
    obj += quad(0.5, 0.5 + 1.5 * px, -0.05, -0.05 + 1.5 * px, 4.0, 5, "lamp", "lamp");
    obj += quad(-20, 20, -20, 20, 9.0, 9, "wall", "wall");
    scene_ = write("s.obj", obj);
    write("s.mtl",
          "newmtl line\nKd 0 0 0\nKe 4 4 4\nnewmtl lamp\nKd 0 0 0\nKe 40 40 40\n"
          "newmtl wall\nKd 0 0 0\n");
    path_ = write(
        "p.json",
        R"({"fps": 30, "keys": [{"frame": 0, "eye": [0, 0, 0], "target": [0, 0, 1]},)"
        R"( {"frame": 12, "eye": [0.3, 0, 0], "target": [0.3, 0, 1]}]})");
  }
  std::vector<Plane<V3f>> render(RenderMode mode, Antialiasing aa) const {
    RunOptions o;
    o.scene = scene_;
    o.path_file = path_;
    o.width = kW;
    o.height = kH;
    o.mode = mode;
    o.antialiasing = aa;
    o.threads = 2;
    std::vector<Plane<V3f>> frames;
    RunHooks hooks;
    hooks.frame = [&](const RunFrame& f) { frames.push_back(f.color); };
    render_walkthrough(o, hooks);
    return frames;
  }
  std::string scene_, path_;
};

TEST_F(ThinFeatures, ALineAndALampKeepTheirEnergyAndWidthAgainstTheReference) {
  const std::vector<Plane<V3f>> ref = render(RenderMode::Reference, Antialiasing::None);
  ASSERT_EQ(ref.size(), static_cast<std::size_t>(kFrames));
  struct Case {
    const char* name;
    RenderMode mode;
    Antialiasing aa;
    bool asserted;  // the defaults; the others are printed for comparison
  };
  for (const Case& c :
       {Case{"trace, coverage (default)", RenderMode::Trace, Antialiasing::Coverage,
             true},
        Case{"hybrid, coverage (default)", RenderMode::Hybrid, Antialiasing::Coverage,
             true},
        Case{"trace, no antialiasing", RenderMode::Trace, Antialiasing::None, false},
        Case{"hybrid, paper filter", RenderMode::Hybrid, Antialiasing::Paper, false}}) {
    const std::vector<Plane<V3f>> test = render(c.mode, c.aa);
    ASSERT_EQ(test.size(), ref.size());
    double worst_energy = 0, worst_width = 0;
    for (std::size_t f = 0; f < ref.size(); ++f) {
      // The line in the left half, the lamp in the right half; rows through each.
      const Feature lr = measure(ref[f], 0, kW / 2, 30, 42),
                    lt = measure(test[f], 0, kW / 2, 30, 42);
      const Feature mr = measure(ref[f], kW / 2, kW, 30, 42),
                    mt = measure(test[f], kW / 2, kW, 30, 42);
      ASSERT_GT(lr.energy, 0);
      ASSERT_GT(mr.energy, 0);
      worst_energy = std::max({worst_energy, std::abs(lt.energy / lr.energy - 1),
                               std::abs(mt.energy / mr.energy - 1)});
      worst_width = std::max(
          {worst_width, std::abs(lt.width - lr.width), std::abs(mt.width - mr.width)});
      if (c.asserted) {
        EXPECT_NEAR(lt.energy, lr.energy, 0.05 * lr.energy) << c.name << ", frame " << f;
        EXPECT_NEAR(mt.energy, mr.energy, 0.05 * mr.energy) << c.name << ", frame " << f;
        EXPECT_LE(std::abs(lt.width - lr.width), 1.0) << c.name << ", frame " << f;
        EXPECT_LE(std::abs(mt.width - mr.width), 1.0) << c.name << ", frame " << f;
      }
    }
    std::printf("  %-28s worst energy off by %5.1f %%, worst width off by %.2f px\n",
                c.name, 100 * worst_energy, worst_width);
  }
}

}  // namespace
}  // namespace wt
