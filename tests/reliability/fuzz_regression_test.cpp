// Every seed and every input a fuzzer once broke the readers with goes through the same
// reader call as the fuzzer's (tools/fuzz/fuzz_targets.hpp): it must return or be refused
// with wt::Error. A crash, a hang or another exception fails the test; under
// tools/run-sanitized-tests.sh so does a memory or undefined-behaviour error.
#include "tools/fuzz/fuzz_targets.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <vector>

namespace wt {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class FuzzInputs : public ::testing::TestWithParam<const char*> {};

TEST_P(FuzzInputs, AreAcceptedOrRefusedWithWtError) {
  const std::string name = GetParam();
  const fuzz::Target call = fuzz::target(name);
  ASSERT_NE(call, nullptr);
  int files = 0;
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
      const auto start = std::chrono::steady_clock::now();
      EXPECT_NO_THROW(call(data.data(), data.size())) << e.path();
      EXPECT_LT(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          5.0)
          << e.path();
      ++files;
    }
  }
  EXPECT_GE(files, 3) << "the seed corpus of " << name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzInputs,
                         ::testing::Values("obj", "path", "exr", "png"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(p.param);
                         });

}  // namespace
}  // namespace wt
