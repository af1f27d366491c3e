// Every seed and every input a fuzzer once broke the readers with goes through the same
// reader call as the fuzzer's (tools/fuzz/fuzz_targets.hpp): it must be read or be
// refused with wt::Error. A crash, a hang (ctest's timeout) or another exception fails
// the test; under tools/run-sanitized-tests.sh so does a memory or undefined-behaviour
// error. The seeds whose names say what they are must come out that way: a reader that
// refused everything would pass the first rule, not this one.
#include "tools/fuzz/fuzz_targets.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace wt {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Seeds that are valid files of their format (written by the project's own writers or by
// hand to the format's rules), and seeds broken on purpose (their names say how).
const std::set<std::string> kValid = {"obj/cube.obj",
                                      "obj/materials.obj",
                                      "obj/negative_indices_crlf.obj",
                                      "path/two_keys.json",
                                      "path/time_keys.json",
                                      "exr/frame_float.exr",
                                      "exr/frame_half_flow.exr",
                                      "png/rgb8.png",
                                      "png/rgb16.png",
                                      "png/palette_2bit.png",
                                      "png/grey_alpha_interlaced.png"};
const std::set<std::string> kBroken = {
    "path/truncated.json", "path/overflow.json",      "path/one_key.json",
    "exr/truncated.exr",   "exr/corrupt_tail.exr",    "exr/window_too_wide.exr",
    "png/truncated.png",   "png/header_too_large.png"};

class FuzzInputs : public ::testing::TestWithParam<const char*> {};

TEST_P(FuzzInputs, AreAcceptedOrRefusedWithWtError) {
  const std::string name = GetParam();
  const fuzz::Target call = fuzz::target(name);
  ASSERT_NE(call, nullptr);
  int files = 0, named = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path("tests/fuzz") / kind / name;
    if (!fs::is_directory(dir)) {
      EXPECT_STRNE(kind, "corpus")
          << dir << " is missing (tests run from the project root)";
      continue;
    }
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::vector<std::uint8_t> data = bytes_of(e.path());
      bool read = false;
      EXPECT_NO_THROW(read = call(data.data(), data.size())) << e.path();
      const std::string seed = name + "/" + e.path().filename().string();
      if (kValid.count(seed)) {
        EXPECT_TRUE(read) << seed << " is a valid file: refused";
      }
      if (kBroken.count(seed)) {
        EXPECT_FALSE(read) << seed << " is broken: accepted";
      }
      if (kValid.count(seed) || kBroken.count(seed)) ++named;
      ++files;
    }
  }
  EXPECT_GE(files, 3) << "the seed corpus of " << name;
  EXPECT_GE(named, 3) << "seeds of " << name << " with a known outcome";
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzInputs,
                         ::testing::Values("obj", "path", "exr", "png"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param);
                         });

}  // namespace
}  // namespace wt
