#include "engine/aqm/human_thresholds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/aqm/spatio_velocity_csf.hpp"
#include "engine/util/error.hpp"

namespace wt {
namespace {

const char* kData = "../shared/data/csf-thresholds.csv";

bool on_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

TEST(HumanThresholds, ModelWithPublishedConstantsAgainstHumanData) {
  if (!std::filesystem::exists(kData)) {
    if (on_ci()) FAIL() << kData << " is missing (CI=true)";
    GTEST_SKIP() << kData << " is not here (run from the project root next to ../shared)";
  }
  const std::vector<HumanThreshold> rows = read_human_thresholds(kData);
  ASSERT_EQ(rows.size(), 119u);
  double squares = 0;
  for (const HumanThreshold& r : rows) {
    ASSERT_GT(r.frequency_cpd, 0);
    const double model =
        1.0 / csf_for_image_velocity(r.frequency_cpd, r.velocity_deg_s(), Tracking::None);
    const double e = std::log10(model * r.sensitivity);
    squares += e * e;
  }
  const double rms = std::sqrt(squares / static_cast<double>(rows.size()));
  std::printf("  RMS log10 error of 1/CSF against %zu human thresholds: %.3f\n",
              rows.size(), rms);
  // Not fitted: the figure is what Kelly-Daly's constants give (README.md); this guards
  // it.
  EXPECT_NEAR(rms, 0.501, 0.01);
}

TEST(HumanThresholds, ReaderNamesTheLineOfABadValue) {
  const auto path = std::filesystem::temp_directory_path() / "wt_aqm_bad_thresholds.csv";
  {
    std::ofstream out(path);
    out << "luminance,s_frequency,ge_sigma,t_frequency,sensitivity,dataset\n";
    out << "30,2,0.5,0,90,ok\n";
    out << "30,abc,0.5,0,90,bad\n";
  }
  try {
    read_human_thresholds(path.string());
    FAIL() << "bad value accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("s_frequency"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(read_human_thresholds("/nonexistent/thresholds.csv"), Error);
}

}  // namespace
}  // namespace wt
