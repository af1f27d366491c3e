#pragma once
// Tests that read ../shared (the project's scenes and data) skip themselves when it is
// absent (a clone elsewhere), except under CI=true, where its absence is a failure.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace wt::testing {

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Evaluates to the path of ../shared/<relative>, or skips / fails the test.
#define WT_REQUIRE_SHARED(var, relative)                                                 \
  const std::filesystem::path var = std::filesystem::path("../shared") / (relative);     \
  if (!std::filesystem::exists(var)) {                                                   \
    if (::wt::testing::in_ci()) FAIL() << var << " is missing, and CI=true requires it"; \
    GTEST_SKIP() << var << " is absent (a clone outside the project): skipped";          \
  }

}  // namespace wt::testing
