#include "engine/aqm/cortex_transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace wt {
namespace {

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

TEST(CortexTransform, MesaIsFlatThenARaisedCosine) {
  EXPECT_EQ(mesa(0.0, 0.5), 1.0);
  EXPECT_EQ(mesa(0.5 - 1.0 / 6.0, 0.5), 1.0);
  EXPECT_NEAR(mesa(0.5, 0.5), 0.5, 1e-12);
  EXPECT_EQ(mesa(0.5 + 1.0 / 6.0, 0.5), 0.0);
}

TEST(CortexTransform, FanFiltersSumToOneAtEveryOrientation) {
  for (double t = -180; t <= 180; t += 0.7) {
    double sum = 0;
    for (int l = 1; l <= kCortexOrientations; ++l) sum += fan_filter(l, deg(t));
    EXPECT_NEAR(sum, 1.0, 1e-12) << t;
  }
}

TEST(CortexTransform, FanWrapsModulo180Degrees) {
  // Orientation 1 is centred at -90 deg, which is also +90 deg: a frequency at +89 deg
  // belongs to it as much as one at -91 deg (the bug of public implementations).
  EXPECT_NEAR(fan_filter(1, deg(89)), fan_filter(1, deg(-91)), 1e-12);
  EXPECT_GT(fan_filter(1, deg(89)), 0.99);
  EXPECT_EQ(fan_filter(1, deg(-90)), 1.0);
  EXPECT_NEAR(fan_filter(4, deg(180)), 1.0,
              1e-12);  // 0 deg and 180 deg are one orientation
  EXPECT_EQ(fan_filter(4, deg(30)), 0.0);
}

TEST(CortexTransform, BankSumsToOneInsideTheNyquistDisc) {
  for (double rho = 0.0005; rho <= 0.5; rho += 0.0005)
    for (double t = -90; t < 90; t += 7.3) {
      double sum = base_filter(rho);
      for (int k = 1; k <= kCortexBands; ++k)
        for (int l = 1; l <= kCortexOrientations; ++l)
          sum += dom_filter(k, rho) * fan_filter(l, deg(t));
      ASSERT_NEAR(sum, 1.0, 1e-5) << "rho " << rho << " theta " << t;
    }
  // Beyond, it is mesa(rho; 1): the corners of the spectrum roll off.
  double sum = base_filter(0.7);
  for (int k = 1; k <= kCortexBands; ++k) sum += dom_filter(k, 0.7);
  EXPECT_NEAR(sum, mesa(0.7, 1.0), 1e-12);
}

TEST(CortexTransform, BandsPeakWhereTheirNeighboursVanish) {
  const double cpd[] = {20, 10, 5, 2.5, 1.25};
  for (int k = 1; k <= kCortexBands; ++k) {
    const double peak = band_peak_cycles_per_pixel(k);
    EXPECT_NEAR(peak * 30, cpd[k - 1], 1e-12);
    EXPECT_NEAR(dom_filter(k, peak), 1.0, 1e-12) << k;
    if (k > 1) {
      EXPECT_NEAR(dom_filter(k - 1, peak), 0.0, 1e-12);
    }
    if (k < kCortexBands) {
      EXPECT_NEAR(dom_filter(k + 1, peak), 0.0, 1e-12);
    }
  }
  EXPECT_NEAR(band_peak_cycles_per_pixel(kBaseBand) * 30, 0.625, 1e-12);
  EXPECT_EQ(base_filter(0.0), 1.0);
  EXPECT_EQ(base_filter(kBaseCutoff), 0.0);
}

TEST(CortexTransform, FiltersAreNeverNegative) {
  for (double rho = 0; rho < 0.8; rho += 1e-4)
    for (int k = 1; k <= kCortexBands; ++k) ASSERT_GE(dom_filter(k, rho), 0.0);
}

TEST(CortexTransform, ChannelsNumberBandsThenOrientations) {
  EXPECT_EQ(kCortexChannels, 31);
  EXPECT_EQ(cortex_channel(0).band, 1);
  EXPECT_EQ(cortex_channel(0).orientation, 1);
  EXPECT_EQ(cortex_channel(29).band, 5);
  EXPECT_EQ(cortex_channel(29).orientation, 6);
  EXPECT_EQ(cortex_channel(30).band, kBaseBand);
  EXPECT_EQ(cortex_channel(30).orientation, 0);
}

// The sparse bank over an FFT's bins: per bin the channel weights add up to 1 (to the
// float precision of the stored weights), the DC goes to the base only.
void check_bank(int w, int h) {
  const CortexFilterBank bank(w, h);
  const int half = w / 2 + 1;
  std::vector<double> sum(bank.bin_count(), 0.0);
  for (int c = 0; c < kCortexChannels; ++c) {
    std::uint32_t previous = 0;
    for (auto e = bank.begin(c); e != bank.end(c); ++e) {
      ASSERT_GE(e->bin, previous);
      previous = e->bin;
      ASSERT_GT(e->weight, 0.0f);
      sum[e->bin] += e->weight;
      if (e->bin == 0) {
        EXPECT_EQ(c, kCortexChannels - 1);
      }
    }
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < half; ++x) {
      const double fy = (2 * y <= h ? y : y - h) / static_cast<double>(h);
      const double rho = std::hypot(x / static_cast<double>(w), fy);
      if (rho <= 0.5) {
        ASSERT_NEAR(sum[y * half + x], 1.0, 1e-5)
            << w << "x" << h << " bin " << x << "," << y;
      }
    }
  EXPECT_EQ(bank.bytes(), CortexFilterBank::bytes_for(w, h));
}

TEST(CortexTransform, SparseBankSumsToOneOverTheSpectrum) {
  check_bank(64, 48);
  check_bank(35, 33);
  check_bank(1, 1);
}

TEST(CortexTransform, ApplyMultipliesTheSpectrumByTheChannelsFilter) {
  const CortexFilterBank bank(16, 12);
  std::vector<std::complex<float>> spectrum(bank.bin_count(), {2.0f, -1.0f}),
      out(bank.bin_count(), {9.0f, 9.0f});
  std::vector<std::complex<float>> total(bank.bin_count(), {0.0f, 0.0f});
  for (int c = 0; c < kCortexChannels; ++c) {
    bank.apply(c, spectrum.data(), out.data());
    for (std::size_t i = 0; i < out.size(); ++i) total[i] += out[i];
  }
  EXPECT_NEAR(total[0].real(), 2.0f, 1e-6);  // the DC passes through the base whole
  EXPECT_NEAR(total[0].imag(), -1.0f, 1e-6);
  EXPECT_NEAR(total[1].real(), 2.0f, 1e-5);
}

}  // namespace
}  // namespace wt
