// The hybrid as users run it: what it skips says so in the stats and the summary, and its
// output does not depend on the thread count (the stages run on their own threads too).
#include "tests/run_process.hpp"
#include "tests/temp_dir.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>

namespace wt {
namespace {

using wt::testing::ProcessResult;
using wt::testing::run_process;

class HybridCli : public wt::testing::TempDirTest {
 protected:
  ProcessResult render(std::vector<std::string> args) {
    args.insert(args.begin(), {WT_BINARY, "render"});
    return run_process(args);
  }
  std::vector<nlohmann::json> stats(const std::string& name) const {
    std::vector<nlohmann::json> lines;
    std::ifstream in(file(name));
    for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
    return lines;
  }
  std::string bytes(const std::string& name) const {
    std::ifstream in(file(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
};

TEST_F(HybridCli, ADiffuseOnlySceneRunsNoSpecularAnalysisAndSaysSo) {
  const ProcessResult r =
      render({"--scene", "cornell", "--frames", "0-30", "--size", "48x36", "--stats",
              file("s.jsonl"), "--out", file("%04d.png")});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  int analyses = 0;
  for (const nlohmann::json& j : stats("s.jsonl"))
    if (j.contains("decisions"))
      for (const nlohmann::json& a : j["decisions"]) {
        ++analyses;
        EXPECT_FALSE(a["specular_analysis"].get<bool>()) << a.dump();
        EXPECT_TRUE(a["retrace_objects"].empty());
      }
  EXPECT_GT(analyses, 0);
  EXPECT_NE(r.err.find("specular analysis skipped in " + std::to_string(analyses)),
            std::string::npos)
      << r.err;
}

TEST_F(HybridCli, ACameraAtRestDerivesWithoutWarping) {
  std::ofstream(file("rest.json")) << R"({"fps": 30, "keys": [
      {"frame": 0, "eye": [0.278, 0.273, -0.8], "target": [0.278, 0.273, 0], "up": [0, 1, 0], "fov": 39.3},
      {"frame": 40, "eye": [0.278, 0.273, -0.8], "target": [0.278, 0.273, 0], "up": [0, 1, 0], "fov": 39.3}]})";
  const ProcessResult r =
      render({"--scene", "cornell", "--path", file("rest.json"), "--size", "48x36",
              "--stats", file("s.jsonl"), "--out", file("%04d.png")});
  ASSERT_TRUE(r.exited(0)) << r.describe();
  int reused = 0, keys = 0;
  for (const nlohmann::json& j : stats("s.jsonl")) {
    if (j["kind"] == "key") {
      ++keys;
      continue;
    }
    EXPECT_TRUE(j["reused_keyframe"].get<bool>()) << j.dump();
    EXPECT_EQ(j["seconds"]["warp"].get<double>(), 0.0);
    EXPECT_EQ(j["traced_share"].get<double>(), 0.0);
    ++reused;
  }
  EXPECT_EQ(keys, 3);  // 0, 25 and the last, 40
  EXPECT_EQ(reused, 38);
  EXPECT_NE(r.err.find("38 frames reused"), std::string::npos) << r.err;
}

TEST_F(HybridCli, OneAndTwoThreadsGiveTheSameFrames) {
  for (const char* threads : {"1", "2"})
    ASSERT_TRUE(render({"--scene", "cornell", "--frames", "0-14", "--size", "40x30",
                        "--key-every", "8", "--threads", threads, "--quiet", "--out",
                        file(std::string("t") + threads + "_%04d.exr")})
                    .exited(0));
  for (int f = 0; f <= 14; ++f) {
    char a[32], b[32];
    std::snprintf(a, sizeof a, "t1_%04d.exr", f);
    std::snprintf(b, sizeof b, "t2_%04d.exr", f);
    EXPECT_EQ(bytes(a), bytes(b)) << "frame " << f;
  }
}

}  // namespace
}  // namespace wt
