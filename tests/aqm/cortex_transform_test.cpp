#include "engine/aqm/cortex_transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace wt {
namespace {

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

TEST(CortexTransform, MesaIsFlatThenASmoothStep) {
  EXPECT_EQ(mesa(0.0, 0.5), 1.0);
  EXPECT_EQ(mesa(0.5 - 1.0 / 6.0, 0.5), 1.0);
  EXPECT_NEAR(mesa(0.5, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(mesa(0.5 + 1.0 / 6.0, 0.5), 0.0, 1e-12);
  EXPECT_EQ(mesa(0.7, 0.5), 0.0);
  // The two sides of a transition add up to 1 and meet the flat parts without a kink:
  // flat to the 7th order, so 1e-2 into the step it has moved by about C(13,7) 1e-14.
  for (double t = 0; t <= 1.0; t += 0.01)
    EXPECT_NEAR(smooth_share(t) + smooth_share(1.0 - t), 1.0, 1e-12) << t;
  EXPECT_LT(1.0 - smooth_share(1e-2), 1e-10);
  EXPECT_LT(smooth_share(1.0 - 1e-2), 1e-10);
  for (double t = 0; t < 1.0; t += 0.01) EXPECT_GE(smooth_share(t), smooth_share(t + 0.01));
}

TEST(CortexTransform, ChannelWeightsPowerSumToOneSoASplitGratingLosesNothing) {
  EXPECT_EQ(channel_weight(1.0), 1.0);
  EXPECT_EQ(channel_weight(0.0), 0.0);
  EXPECT_NEAR(channel_weight(0.5), std::pow(0.5, 1.0 / 3.5), 1e-15);
  // Between two orientations (15 deg: shares 0.5 and 0.5) the weights' 3.5-th powers
  // still add up to 1: after probability summation the split costs nothing.
  double sum = 0;
  for (int l = 1; l <= kCortexOrientations; ++l)
    sum += std::pow(channel_weight(fan_filter(l, deg(15))), 3.5);
  EXPECT_NEAR(sum, 1.0, 1e-12);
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
  // The bank's weights: their 3.5-th powers add up to 1 at every frequency of the
  // Nyquist disc, near the spectrum's edge (the symmetric blend) too.
  for (double fx = 0; fx <= 0.5; fx += 0.013)
    for (double fy = -0.5; fy <= 0.5; fy += 0.017) {
      const double rho = std::hypot(fx, fy);
      if (rho > 0.5) continue;
      double sum = std::pow(channel_weight(base_filter(rho)), 3.5);
      for (int k = 1; k <= kCortexBands; ++k)
        for (int l = 1; l <= kCortexOrientations; ++l)
          sum += std::pow(channel_weight(dom_filter(k, rho) * fan_share(l, fx, fy)), 3.5);
      ASSERT_NEAR(sum, 1.0, 1e-9) << fx << ", " << fy;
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
  EXPECT_NEAR(base_filter(kBaseCutoff), 0.0, 1e-12);
  EXPECT_EQ(base_filter(kBaseCutoff * 1.01), 0.0);
}

// The FFT's spectrum is periodic: the bin at (0.5, fy) is also (-0.5, fy), i.e. (0.5, -fy)
// by symmetry. An oblique fan that differs there jumps, and a sharp edge rings along the
// rows and columns of the whole frame. At the edge every orientation's share is the same
// for theta and -theta; away from it the fans are untouched.
TEST(CortexTransform, FansAreContinuousAcrossTheSpectrumsEdge) {
  for (int l = 1; l <= kCortexOrientations; ++l)
    for (double f = -0.5; f <= 0.5; f += 0.01) {
      EXPECT_NEAR(fan_share(l, 0.5, f), fan_share(l, 0.5, -f), 1e-12) << l << " " << f;
      EXPECT_NEAR(fan_share(l, f, 0.5), fan_share(l, -f, 0.5), 1e-12) << l << " " << f;
      // and smoothly: one bin of a 256 px FFT inside the edge, nearly the same
      EXPECT_NEAR(fan_share(l, 0.5 - 1.0 / 256, f), fan_share(l, 0.5 - 1.0 / 256, -f), 1e-2);
    }
  for (int l = 1; l <= kCortexOrientations; ++l)
    for (double t = -90; t <= 90; t += 3) {
      const double fx = 0.44 * std::cos(deg(t)), fy = 0.44 * std::sin(deg(t));
      EXPECT_EQ(fan_share(l, fx, fy), fan_filter(l, std::atan2(fy, fx))) << l << " " << t;
    }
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

// The sparse bank over an FFT's bins: per bin the channel weights' 3.5-th powers add up
// to 1 (to the float precision of the stored weights), the DC goes to the base only.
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
      sum[e->bin] += std::pow(static_cast<double>(e->weight), 3.5);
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
        ASSERT_NEAR(sum[y * half + x], 1.0, 2e-6)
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
  std::vector<std::complex<float>> spectrum(bank.bin_count()), out(bank.bin_count());
  for (std::size_t i = 0; i < spectrum.size(); ++i)
    spectrum[i] = {2.0f + static_cast<float>(i), -1.0f};
  for (int c = 0; c < kCortexChannels; ++c) {
    std::fill(out.begin(), out.end(), std::complex<float>(9.0f, 9.0f));
    bank.apply(c, spectrum.data(), out.data());
    std::vector<bool> listed(out.size(), false);
    for (auto e = bank.begin(c); e != bank.end(c); ++e) {
      listed[e->bin] = true;
      EXPECT_EQ(out[e->bin], spectrum[e->bin] * e->weight) << c;
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!listed[i]) {
        EXPECT_EQ(out[i], std::complex<float>(0.0f, 0.0f)) << c << " " << i;
      }
    }
  }
  // The DC passes through the base whole.
  ASSERT_EQ(bank.begin(kCortexChannels - 1)->bin, 0u);
  EXPECT_EQ(bank.begin(kCortexChannels - 1)->weight, 1.0f);
}

}  // namespace
}  // namespace wt
