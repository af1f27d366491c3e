#include "engine/aqm/human_thresholds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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
  // The truth the figure is checked against: Kelly's spatio-velocity CSF with Daly's
  // constants, written out here from the paper (Daly 1998; shared/design/AQM.md), not
  // taken from the engine: CSF(rho, v) = c0 k v c2 (2 pi c1 rho)^2
  // exp(-4 pi c1 rho / rho_max), k = 6.1 + 7.3 |log10(c2 v / 3)|^3,
  // rho_max = 45.9 / (c2 v + 2), c0 = 1.14, c1 = 0.67, c2 = 1.7, v at least the eye's
  // drift of 0.15 deg/s (observers fixate: no pursuit).
  auto published_csf = [](double rho, double v) {
    const double pi = 3.14159265358979323846;
    v = std::max(std::abs(v), 0.15);
    const double c0 = 1.14, c1 = 0.67, c2 = 1.7;
    const double k = 6.1 + 7.3 * std::pow(std::abs(std::log10(c2 * v / 3.0)), 3.0);
    const double rho_max = 45.9 / (c2 * v + 2.0);
    return c0 * k * c2 * v * std::pow(2 * pi * c1 * rho, 2.0) *
           std::exp(-4 * pi * c1 * rho / rho_max);
  };
  double squares = 0, published_squares = 0;
  for (const HumanThreshold& r : rows) {
    ASSERT_GT(r.frequency_cpd, 0);
    const double csf =
        csf_for_image_velocity(r.frequency_cpd, r.velocity_deg_s(), Tracking::None);
    const double published = published_csf(r.frequency_cpd, r.velocity_deg_s());
    EXPECT_NEAR(csf / published, 1.0, 1e-9)
        << r.frequency_cpd << " cpd, " << r.velocity_deg_s() << " deg/s";
    const double e = std::log10(r.sensitivity / csf);
    const double pe = std::log10(r.sensitivity / published);
    squares += e * e;
    published_squares += pe * pe;
  }
  const double rms = std::sqrt(squares / static_cast<double>(rows.size()));
  const double published_rms =
      std::sqrt(published_squares / static_cast<double>(rows.size()));
  std::printf(
      "  RMS log10 error of 1/CSF against %zu human thresholds: %.3f (the published "
      "formula: %.3f)\n",
      rows.size(), rms, published_rms);
  // Not fitted: the figure is what Kelly-Daly's constants give (README.md's 0.501).
  EXPECT_NEAR(rms, published_rms, 1e-6);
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
