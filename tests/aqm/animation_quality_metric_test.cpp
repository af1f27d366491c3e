#include "engine/aqm/animation_quality_metric.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "engine/util/error.hpp"
#include "tests/aqm/test_images.hpp"

namespace wt {
namespace {

using test::grey;
using test::textured;
using test::with_grating;

bool same_bits(const Plane<float>& a, const Plane<float>& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.data(), b.data(), a.bytes()) == 0;
}

// Some noise in the middle of the frame: a warping error's kind of difference.
Plane<V3f> with_noise(const Plane<V3f>& base, float amplitude) {
  Plane<V3f> p = base;
  for (int y = p.height() / 4; y < 3 * p.height() / 4; ++y)
    for (int x = p.width() / 4; x < 3 * p.width() / 4; ++x)
      p(x, y) += V3f(amplitude * (test::hash01(x, y, 9) - 0.5f));
  return p;
}

TEST(AnimationQualityMetric, IdenticalFramesGiveZeroEverywhere) {
  const Plane<V3f> a = textured(96, 64);
  AnimationQualityMetric metric(96, 64);
  const AqmResult r = metric.compare(a, a, V2f(3, -1));
  for (std::size_t i = 0; i < r.probability.size(); ++i) {
    ASSERT_EQ(r.probability[i], 0.0f);
    ASSERT_EQ(r.jnd[i], 0.0f);
  }
  EXPECT_EQ(r.max_probability, 0.0);
  EXPECT_EQ(r.mean_probability, 0.0);
  EXPECT_EQ(r.share_above_1jnd, 0.0);
}

TEST(AnimationQualityMetric, IsSymmetricInItsTwoFrames) {
  // Mutual masking (the smaller elevation) and a mean over both frames make it exact.
  const Plane<V3f> a = textured(80, 60), b = with_noise(a, 0.08f);
  Plane<V2f> flow(80, 60, V2f(0, 0));
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x)
      flow(x, y) = V2f(0.05f * static_cast<float>(x), -0.03f * static_cast<float>(y));
  AnimationQualityMetric metric(80, 60);
  const AqmResult ab = metric.compare(a, b, flow), ba = metric.compare(b, a, flow);
  EXPECT_TRUE(same_bits(ab.probability, ba.probability));
  EXPECT_GT(ab.max_probability, 0.5);
}

TEST(AnimationQualityMetric, SeesAnObviousChangeAndNotAnInvisibleOne) {
  const Plane<V3f> a = grey(64, 64, 0.5f);
  Plane<V3f> b = a;
  for (int y = 24; y < 40; ++y)
    for (int x = 24; x < 40; ++x) b(x, y) = V3f(0.6f, 0.6f, 0.6f);
  AnimationQualityMetric metric(64, 64);
  const AqmResult r = metric.compare(a, b, V2f(0, 0));
  EXPECT_GT(r.max_probability, 0.999);
  EXPECT_GT(r.share_above_2jnd, 0.02);
  EXPECT_LT(r.probability(2, 2), 0.5);  // far from the square
  // 1e-4 contrast is far below any threshold (1/CSF >= 1/245).
  Plane<V3f> c = a;
  c(32, 32) = V3f(0.50005f, 0.50005f, 0.50005f);
  EXPECT_LT(metric.compare(a, c, V2f(0, 0)).max_probability, 1e-3);
}

TEST(AnimationQualityMetric, SeesAUniformChangeOfBrightness) {
  // The base band carries the mean: its contrast is measured from the common mean, so a
  // uniform step is seen and a uniform field does not mask itself.
  AnimationQualityMetric metric(64, 64);
  const AqmResult r = metric.compare(grey(64, 64, 0.5f), grey(64, 64, 0.525f), V2f(0, 0));
  EXPECT_GT(r.share_above_1jnd, 0.99);
  EXPECT_EQ(
      metric.compare(grey(64, 64, 0.5f), grey(64, 64, 0.5f), V2f(0, 0)).max_probability,
      0.0);
  EXPECT_LT(metric.compare(grey(64, 64, 0.5f), grey(64, 64, 0.5005f), V2f(0, 0))
                .max_probability,
            0.01);
}

TEST(AnimationQualityMetric, IsBitIdenticalAcrossRunsInstancesAndThreads) {
  const Plane<V3f> a = textured(72, 54), b = with_noise(a, 0.05f);
  AnimationQualityMetric two(72, 54, {}, 2), one(72, 54, {}, 1);
  const AqmResult first = two.compare(a, b, V2f(2, 1));
  EXPECT_TRUE(same_bits(first.probability, two.compare(a, b, V2f(2, 1)).probability));
  EXPECT_TRUE(same_bits(first.probability, one.compare(a, b, V2f(2, 1)).probability));
  AnimationQualityMetric fresh(72, 54);
  const AqmResult again = fresh.compare(a, b, V2f(2, 1));
  EXPECT_TRUE(same_bits(first.probability, again.probability));
  EXPECT_TRUE(same_bits(first.jnd, again.jnd));
  EXPECT_EQ(first.mean_probability, again.mean_probability);
}

// A caller that compares seldom frees the scratch in between (the segment analysis); the
// next compare allocates it again and gives the same bits.
TEST(AnimationQualityMetric, ReleasingItsScratchChangesNoResult) {
  const Plane<V3f> a = textured(72, 54), b = with_noise(a, 0.05f);
  Plane<V2f> velocity(72, 54);
  for (std::size_t i = 0; i < velocity.size(); ++i)
    velocity[i] = V2f(static_cast<float>(i % 7) - 3.0f, 0.5f * static_cast<float>(i % 5));
  for (int threads : {1, 2}) {
    AnimationQualityMetric metric(72, 54, {}, threads);
    const AqmResult first = metric.compare(a, b, velocity);
    metric.release_scratch();
    EXPECT_EQ(metric.allocated_bytes(),
              AnimationQualityMetric::working_set_bytes(72, 54, threads) -
                  AnimationQualityMetric::scratch_bytes(72, 54, threads));
    const AqmResult again = metric.compare(a, b, velocity);
    EXPECT_EQ(metric.allocated_bytes(),
              AnimationQualityMetric::working_set_bytes(72, 54, threads));
    EXPECT_TRUE(same_bits(first.probability, again.probability)) << threads;
    EXPECT_TRUE(same_bits(first.jnd, again.jnd)) << threads;
    metric.release_scratch();
    metric.release_scratch();  // twice is once
    EXPECT_TRUE(same_bits(first.probability, metric.compare(a, b, velocity).probability));
  }
}

TEST(AnimationQualityMetric, WorksOnTinyOddAndPrimeSizes) {
  for (auto [w, h] : {std::pair{1, 1}, {3, 2}, {2, 3}, {7, 5}, {13, 1}, {101, 67}}) {
    const Plane<V3f> a = textured(w, h), b = with_noise(a, 0.2f);
    AnimationQualityMetric metric(w, h);
    const AqmResult same = metric.compare(a, a, V2f(1, 1));
    EXPECT_EQ(same.max_probability, 0.0) << w << "x" << h;
    const AqmResult r = metric.compare(a, b, V2f(1, 1));
    ASSERT_EQ(r.probability.width(), w);
    ASSERT_EQ(r.probability.height(), h);
    for (std::size_t i = 0; i < r.probability.size(); ++i) {
      ASSERT_TRUE(std::isfinite(r.probability[i]));
      ASSERT_TRUE(r.probability[i] >= 0.0f && r.probability[i] <= 1.0f);
    }
  }
}

TEST(AnimationQualityMetric, RefusesNaNInfAndMismatchedSizes) {
  const Plane<V3f> a = grey(8, 8, 0.5f);
  AnimationQualityMetric metric(8, 8);
  Plane<V3f> bad = a;
  bad(3, 4).x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(metric.compare(a, bad, V2f(0, 0)), Error);
  EXPECT_THROW(metric.compare(bad, a, V2f(0, 0)), Error);
  bad(3, 4).x = std::numeric_limits<float>::infinity();
  try {
    metric.compare(a, bad, V2f(0, 0));
    FAIL() << "Inf accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("test frame"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(3, 4)"), std::string::npos) << e.what();
  }
  Plane<V2f> flow(8, 8, V2f(0, 0));
  flow(0, 0).y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(metric.compare(a, a, flow), Error);
  EXPECT_THROW(metric.compare(a, a, V2f(std::numeric_limits<float>::infinity(), 0)),
               Error);
  EXPECT_THROW(metric.compare(a, grey(8, 9, 0.5f), V2f(0, 0)), Error);
  EXPECT_THROW(metric.compare(grey(9, 8, 0.5f), grey(9, 8, 0.5f), V2f(0, 0)), Error);
  EXPECT_THROW(metric.compare(a, a, Plane<V2f>(4, 4, V2f(0, 0))), Error);
  EXPECT_THROW(AnimationQualityMetric(0, 8), Error);
  EXPECT_THROW(AnimationQualityMetric(8, 8, {}, 3), Error);
  ViewingConditions v;
  v.ppd = -1;
  EXPECT_THROW(AnimationQualityMetric(8, 8, v), Error);
}

// On one thread and on two (one thread holds one set of scratch planes).
TEST(AnimationQualityMetric, TellsItsWorkingSetBeforeItIsBuilt) {
  for (auto [w, h] : {std::pair{640, 480}, {33, 17}, {1, 1}})
    for (int threads : {1, 2}) {
      const std::size_t predicted =
          AnimationQualityMetric::working_set_bytes(w, h, threads);
      AnimationQualityMetric metric(w, h, {}, threads);
      // Its scratch comes with the first compare.
      EXPECT_EQ(predicted - AnimationQualityMetric::scratch_bytes(w, h, threads),
                metric.allocated_bytes())
          << w << "x" << h << ", " << threads;
      const Plane<V3f> image = grey(w, h, 0.5f);
      metric.compare(image, image, V2f(1, 0));
      EXPECT_EQ(predicted, metric.allocated_bytes()) << w << "x" << h << ", " << threads;
    }
  EXPECT_LT(AnimationQualityMetric::working_set_bytes(640, 480), 32u << 20);
  EXPECT_EQ(AnimationQualityMetric::working_set_bytes(33, 17, 2),
            AnimationQualityMetric::scratch_bytes(33, 17, 2) +
                AnimationQualityMetric::resident_bytes(33, 17) +
                2 * 33 * 17 * sizeof(float));
  // The second thread's scratch: at least its four real planes, each the padded image.
  const std::size_t one = AnimationQualityMetric::working_set_bytes(640, 480, 1),
                    two = AnimationQualityMetric::working_set_bytes(640, 480, 2);
  EXPECT_LT(one, two);
  EXPECT_GT(two - one, 4u * 640u * 480u * sizeof(float));
}

TEST(AnimationQualityMetric, DisplayModelAppliesExposureAndClamp) {
  const Plane<V3f> a = textured(48, 40), b = with_noise(a, 0.1f);
  Plane<V3f> a2 = a, b2 = b;
  for (std::size_t i = 0; i < a.size(); ++i) a2[i] *= 2.0f, b2[i] *= 2.0f;
  ViewingConditions half;
  half.exposure = 0.5;
  AnimationQualityMetric plain(48, 40), exposed(48, 40, half);
  EXPECT_TRUE(same_bits(plain.compare(a, b, V2f(0, 0)).probability,
                        exposed.compare(a2, b2, V2f(0, 0)).probability));
  // Differences above white are not displayed.
  EXPECT_EQ(
      plain.compare(grey(48, 40, 1.5f), grey(48, 40, 3.0f), V2f(0, 0)).max_probability,
      0.0);
}

TEST(AnimationQualityMetric, UniformVelocityEqualsAConstantField) {
  const Plane<V3f> a = textured(40, 30), b = with_noise(a, 0.06f);
  AnimationQualityMetric metric(40, 30);
  EXPECT_TRUE(
      same_bits(metric.compare(a, b, V2f(1.5f, -2)).probability,
                metric.compare(a, b, Plane<V2f>(40, 30, V2f(1.5f, -2))).probability));
}

TEST(AnimationQualityMetric, JndMapReadsTheProbabilityMap) {
  const Plane<V3f> a = textured(40, 30), b = with_noise(a, 0.03f);
  AnimationQualityMetric metric(40, 30);
  const AqmResult r = metric.compare(a, b, V2f(0, 0));
  for (std::size_t i = 0; i < r.probability.size(); ++i)
    if (r.probability[i] < 0.999f) {
      ASSERT_NEAR(r.jnd[i], jnd(r.probability[i]), 1e-3 + 1e-3 * r.jnd[i]);
    }
  EXPECT_DOUBLE_EQ(r.share_above_1jnd, share_above(r.probability, 0.75));
  EXPECT_DOUBLE_EQ(r.share_above_2jnd, share_above(r.probability, 0.9375));
}

// Pair differing in fine detail (a 10 cpd grating at 30 ppd, band 2) on a plain field, so
// that what changes with velocity is the contrast sensitivity alone: on a textured frame
// the texture's own band content masks the grating, and where masking dominates (slope 1
// in bands 1-3) the sensitivity cancels out of the ratio of difference to threshold.
struct FineDetailPair {
  Plane<V3f> reference = grey(128, 96, 0.4f);
  Plane<V3f> test = with_grating(reference, 1.0 / 3.0, 0.08);
};

TEST(AnimationQualityMetric, FasterMotionHidesFineDetailWithoutTracking) {
  const FineDetailPair pair;
  ViewingConditions none;
  none.tracking = Tracking::None;
  AnimationQualityMetric metric(128, 96, none);
  std::vector<double> share;
  for (float v : {0.0f, 1.0f, 2.0f, 4.0f, 8.0f})
    share.push_back(
        metric.compare(pair.reference, pair.test, V2f(v, 0)).share_above_1jnd);
  EXPECT_GT(share[0], 0.3);
  EXPECT_LT(share[1], share[0]);
  EXPECT_LT(share[2], share[1]);
  for (std::size_t i = 1; i < share.size(); ++i) EXPECT_LE(share[i], share[i - 1]) << i;
  EXPECT_LT(share.back(), 0.01);
}

TEST(AnimationQualityMetric, MotionAlongTheStripesDoesNotBlurThem) {
  const FineDetailPair pair;
  ViewingConditions none;
  none.tracking = Tracking::None;
  AnimationQualityMetric metric(128, 96, none);
  const double still =
      metric.compare(pair.reference, pair.test, V2f(0, 0)).share_above_1jnd;
  const double along = metric.compare(pair.reference, pair.test, V2f(0, 4))
                           .share_above_1jnd;  // stripes are vertical
  const double across =
      metric.compare(pair.reference, pair.test, V2f(4, 0)).share_above_1jnd;
  EXPECT_NEAR(along, still, 0.05);
  EXPECT_LT(across, 0.5 * still);
}

TEST(AnimationQualityMetric, SmoothPursuitKeepsMovingDetailVisible) {
  const FineDetailPair pair;
  ViewingConditions pursuit, none, conservative;
  none.tracking = Tracking::None;
  conservative.tracking = Tracking::Conservative;
  AnimationQualityMetric p(128, 96, pursuit), n(128, 96, none), c(128, 96, conservative);
  const V2f fast(3, 0);
  const double tracked = p.compare(pair.reference, pair.test, fast).share_above_1jnd;
  const double untracked = n.compare(pair.reference, pair.test, fast).share_above_1jnd;
  EXPECT_GT(tracked, untracked + 0.2);
  EXPECT_GE(c.compare(pair.reference, pair.test, fast).share_above_1jnd, tracked);
}

}  // namespace
}  // namespace wt
