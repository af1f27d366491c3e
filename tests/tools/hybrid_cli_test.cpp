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
  // A render of `args` with its stats in `name` (its frames beside them): the stats
  // lines and what it printed (no lines where it failed; the failure is reported).
  struct StatsRun {
    std::vector<nlohmann::json> lines;
    std::string err;
  };
  StatsRun render_with_stats(std::vector<std::string> args, const std::string& name) {
    args.insert(args.end(), {"--stats", file(name), "--out", file(name + "_%04d.png")});
    const ProcessResult r = render(args);
    EXPECT_TRUE(r.exited(0)) << r.describe();
    if (!r.exited(0)) return {{}, r.err};
    return {stats(name), r.err};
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

TEST_F(HybridCli, HolesAreShadedFromTheSegmentsMiddleFrameAndTheStatsSaySo) {
  // The atrium's segment 100-125 (its largest holes), small: the middle frame is derived
  // ahead on the segment's first derived frame, and the others shade holes from it; with
  // --hole-shading trace none is, and the same pixels are traced.
  std::vector<std::string> common{"--frames",  "100-124", "--size",   "80x60",
                                  "--threads", "2",       "--filter", "none"};
  std::vector<std::string> traced = common;
  traced.insert(traced.end(), {"--hole-shading", "trace"});
  const StatsRun run[2] = {render_with_stats(common, "m.jsonl"),
                           render_with_stats(traced, "t.jsonl")};
  ASSERT_EQ(run[0].lines.size(), 25u);
  ASSERT_EQ(run[1].lines.size(), 25u);
  double from_middle = 0, ahead = 0;
  std::uint64_t hits_from_middle = 0;
  for (std::size_t i = 0; i < run[0].lines.size(); ++i) {
    const nlohmann::json &m = run[0].lines[i], &t = run[1].lines[i];
    ASSERT_EQ(m["frame"], t["frame"]);
    // The re-traced mirror and glass rays' diffuse hits: some from the middle frame (its
    // own mirror and glass hits, or its pixels), counted among those from records.
    if (m.contains("secondary_hits")) {
      const nlohmann::json& h = m["secondary_hits"];
      EXPECT_LE(h["from_middle"].get<std::uint64_t>(),
                h["from_keyframes"].get<std::uint64_t>());
      hits_from_middle += h["from_middle"].get<std::uint64_t>();
      EXPECT_EQ(t["secondary_hits"]["from_middle"].get<std::uint64_t>(), 0u);
      EXPECT_EQ(t["secondary_hits"]["diffuse"], h["diffuse"]);
    }
    const double share = m["traced_share_from_middle"].get<double>();
    EXPECT_LE(share, m["traced_share"].get<double>()) << m.dump();
    EXPECT_EQ(t["traced_share_from_middle"].get<double>(), 0.0);
    EXPECT_EQ(t["middle_traced_share"].get<double>(), 0.0);
    EXPECT_EQ(m["traced_share_holes"], t["traced_share_holes"]) << m["frame"];
    from_middle += share;
    const double traced_ahead = m["middle_traced_share"].get<double>();
    if (m["frame"] == 101) {
      EXPECT_GT(traced_ahead, 0.0);  // the segment's first derived frame
    } else {
      EXPECT_EQ(traced_ahead, 0.0) << m["frame"];
    }
    ahead += traced_ahead;
  }
  EXPECT_GT(hits_from_middle, 0u);
  EXPECT_GT(from_middle, 0.5 * ahead);  // the frames shade more than the middle traced
  EXPECT_NE(run[0].err.find("shaded from their segments' middle frames"),
            std::string::npos)
      << run[0].err;
  EXPECT_EQ(run[1].err.find("shaded from their segments' middle frames"),
            std::string::npos)
      << run[1].err;
}

TEST_F(HybridCli, TracedPixelsAreShadedFromTheKeyframesAndTheStatsSaySo) {
  // The atrium's frames 100-112, small: by default the derived frames' traced diffuse
  // pixels (most of them edges) take their shading from the keyframes; with
  // --traced-shading trace none does, and the same pixels are traced.
  std::vector<std::string> common{"--frames",  "100-112", "--size",   "80x60",
                                  "--threads", "2",       "--filter", "none"};
  std::vector<std::string> traced = common;
  traced.insert(traced.end(), {"--traced-shading", "trace"});
  const StatsRun run[2] = {render_with_stats(common, "k.jsonl"),
                           render_with_stats(traced, "t.jsonl")};
  ASSERT_EQ(run[0].lines.size(), 13u);
  ASSERT_EQ(run[1].lines.size(), 13u);
  double from_keyframes = 0, edges = 0;
  for (std::size_t i = 0; i < run[0].lines.size(); ++i) {
    const nlohmann::json &k = run[0].lines[i], &t = run[1].lines[i];
    ASSERT_EQ(k["frame"], t["frame"]);
    EXPECT_EQ(k["traced_share"], t["traced_share"]) << k["frame"];
    EXPECT_NE(k["fingerprint"], t["fingerprint"]);
    const double share = k["traced_share_from_keyframes"].get<double>();
    EXPECT_LE(share, k["traced_share"].get<double>()) << k.dump();
    EXPECT_EQ(t["traced_share_from_keyframes"].get<double>(), 0.0);
    if (k["kind"] == "key") {
      EXPECT_EQ(share, 0.0);
      continue;
    }
    from_keyframes += share;
    edges += k["traced_share_edges"].get<double>();
  }
  EXPECT_GT(from_keyframes, 0.5 * edges);
  EXPECT_NE(run[0].err.find("shaded from the keyframes' pixels"), std::string::npos)
      << run[0].err;
  EXPECT_EQ(run[1].err.find("shaded from the keyframes' pixels"), std::string::npos)
      << run[1].err;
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
