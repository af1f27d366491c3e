// The diffuse hits a keyframe's mirror and glass rays shaded, kept for its derived frames
// (engine/warp/keyframe_reflections.hpp): a point is shaded from the records of its
// object, on its side, within their footprint of it; nothing else, whatever the order
// the records came in, their sizes, or values that are not numbers. And the tracer that
// keeps them: the same frame as without, the same records for any thread count, capped.
#include "engine/warp/keyframe_reflections.hpp"

#include "engine/scene/builtin_scenes.hpp"
#include "engine/stream/keyframe_stage.hpp"
#include "engine/trace/tracer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace wt {
namespace {

const V3f kUp(0, 1, 0);

SecondaryHit hit(const V3f& p, float footprint, const V3f& shading, std::uint32_t id = 3,
                 const V3f& n = kUp) {
  return {p, n, id, footprint, shading};
}

TEST(KeyframeReflections, APointIsShadedFromTheRecordsWithinTheirFootprint) {
  // Records 0.1 m apart on a floor, footprint 0.1, values within a tenth of each other:
  // between two each weighs by its tent, a third a footprint away does not count.
  const KeyframeReflections r({hit({0, 0, 0}, 0.1f, {1, 1, 1}),
                               hit({0.1f, 0, 0}, 0.1f, {1.08f, 1.08f, 1.08f}),
                               hit({0.2f, 0, 0}, 0.1f, {1.04f, 1.04f, 1.04f})});
  EXPECT_EQ(r.size(), 3u);
  V3f s;
  // (The records hold half floats: 1.08 is 1.080078.)
  ASSERT_TRUE(r.sample(3, {0.05f, 0, 0}, kUp, 0.1f, s));
  EXPECT_NEAR(s.x, 1.04f, 1e-4f);  // half way: equal weights
  ASSERT_TRUE(r.sample(3, {0.075f, 0, 0}, kUp, 0.1f, s));
  EXPECT_NEAR(s.x, 1.0f * 0.25f + 1.08f * 0.75f, 1e-4f);
  ASSERT_TRUE(r.sample(3, {0.12f, 0.01f, 0}, kUp, 0.1f, s));  // off the plane
  EXPECT_GT(s.x, 1.04f);
  EXPECT_LT(s.x, 1.08f);
  // Where only one record is within reach it cannot tell: the point is shaded.
  EXPECT_FALSE(r.sample(3, {-0.05f, 0, 0}, kUp, 0.1f, s));
  EXPECT_FALSE(r.sample(3, {0.1f, 0.09f, 0}, kUp, 0.1f, s));
  EXPECT_FALSE(r.sample(3, {0.35f, 0, 0}, kUp, 0.1f, s));
}

TEST(KeyframeReflections, RecordsThatDisagreeLieAcrossAnEdgeAndShadeNothing) {
  // A shadow's edge between two records: their mean would be wrong on both sides.
  const KeyframeReflections edge(
      {hit({0, 0, 0}, 0.1f, {1, 1, 1}), hit({0.1f, 0, 0}, 0.1f, {0.2f, 0.2f, 0.2f})});
  V3f s;
  EXPECT_FALSE(edge.sample(3, {0.05f, 0, 0}, kUp, 0.1f, s));
  // Just within the range (the channels' sums within a tenth of the brightest), and
  // just beyond it.
  const KeyframeReflections close(
      {hit({0, 0, 0}, 0.1f, {1, 1, 1}), hit({0.1f, 0, 0}, 0.1f, {0.91f, 0.91f, 0.91f})});
  EXPECT_TRUE(close.sample(3, {0.05f, 0, 0}, kUp, 0.1f, s));
  const KeyframeReflections apart(
      {hit({0, 0, 0}, 0.1f, {1, 1, 1}), hit({0.1f, 0, 0}, 0.1f, {0.89f, 0.89f, 0.89f})});
  EXPECT_FALSE(apart.sample(3, {0.05f, 0, 0}, kUp, 0.1f, s));
}

// Two agreeing records about p, 0.04 apart, footprint 0.05 (the usual case).
KeyframeReflections pair_at(const V3f& p, std::uint32_t id = 3, const V3f& n = kUp) {
  return KeyframeReflections({hit(p - V3f(0.02f, 0, 0), 0.05f, {1, 1, 1}, id, n),
                              hit(p + V3f(0.02f, 0, 0), 0.05f, {1, 1, 1}, id, n)});
}

TEST(KeyframeReflections, OtherObjectsOtherSidesAndNonNumbersFindNothing) {
  const KeyframeReflections r = pair_at({1, 2, 3});
  V3f s(-7, -7, -7);
  EXPECT_FALSE(r.sample(4, {1, 2, 3}, kUp, 0.05f, s));   // another object
  EXPECT_FALSE(r.sample(3, {1, 2, 3}, -kUp, 0.05f, s));  // its other side
  EXPECT_FALSE(r.sample(3, {1, 2, 3}, V3f(0, 0.99f, 0.141f).normalized(), 0.05f, s));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(r.sample(3, {nan, 2, 3}, kUp, 0.05f, s));
  EXPECT_FALSE(r.sample(3, {1, 2, inf}, kUp, 0.05f, s));
  EXPECT_FALSE(r.sample(3, {1, 2, 3}, V3f(nan, nan, nan), 0.05f, s));
  EXPECT_FALSE(r.sample(3, {1e30f, 2, 3}, kUp, 0.05f, s));
  EXPECT_EQ(s, V3f(-7, -7, -7));  // untouched
  // A normal within the tolerance still matches; a footprint not a number or zero
  // searches every size.
  EXPECT_TRUE(r.sample(3, {1, 2, 3}, V3f(0, 0.998f, 0.063f).normalized(), 0.05f, s));
  EXPECT_TRUE(r.sample(3, {1, 2, 3}, kUp, nan, s));
  EXPECT_TRUE(r.sample(3, {1, 2, 3}, kUp, 0.0f, s));
  // Nothing kept: nothing found.
  const KeyframeReflections empty(SecondaryHits{});
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_FALSE(empty.sample(3, {1, 2, 3}, kUp, 0.05f, s));
}

TEST(KeyframeReflections, RecordsThatAreNotFiniteOrHaveNoFootprintAreLeftOut) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const V3f a(-0.02f, 0, 0), b(0.02f, 0, 0);
  const KeyframeReflections r({hit(a, 0.05f, {1, 1, 1}), hit(b, 0.05f, {1, 1, 1}),
                               hit({nan, 0, 0}, 0.05f, {9, 9, 9}), hit(a, nan, {9, 9, 9}),
                               hit(a, 0.0f, {9, 9, 9}), hit(a, -1.0f, {9, 9, 9}),
                               hit(a, inf, {9, 9, 9}), hit(b, 0.05f, {inf, 0, 0}),
                               hit(b, 0.05f, {9, 9, 9}, 3, V3f(nan, 0, 0)),
                               hit({1e20f, 0, 0}, 0.05f, {9, 9, 9})});
  EXPECT_EQ(r.size(), 2u);
  V3f s;
  ASSERT_TRUE(r.sample(3, {0, 0, 0}, kUp, 0.05f, s));
  EXPECT_EQ(s, V3f(1, 1, 1));
}

TEST(KeyframeReflections, RecordsOfEverySizeAreFoundByPointsOfTheirSize) {
  // Footprints from 10 um to 10 m, each a pair of records far from the others: a point
  // of about their footprint finds them, at any place within their reach.
  SecondaryHits hits;
  for (int k = -5; k <= 1; ++k) {
    const auto f = static_cast<float>(std::pow(10.0, k));
    // Apart by more than the largest footprint; the smallest at the origin, where a
    // float resolves them.
    const V3f centre(30.0f * static_cast<float>(k + 5), 0, 0);
    hits.push_back(
        hit(centre - V3f(0.3f * f, 0, 0), f, {static_cast<float>(k + 6), 1, 0}));
    hits.push_back(
        hit(centre + V3f(0.3f * f, 0, 0), f, {static_cast<float>(k + 6), 1, 0}));
  }
  const KeyframeReflections r(hits);
  for (std::size_t j = 0; j < hits.size(); j += 2) {
    const float f = hits[j].footprint;
    const V3f centre = (hits[j].position + hits[j + 1].position) * 0.5f;
    for (const float scale : {0.6f, 1.0f, 1.7f})
      for (const float along : {0.0f, 0.3f, -0.6f}) {
        V3f s;
        const V3f p = centre + V3f(along, 0.2f * along, 0) * f;
        ASSERT_TRUE(r.sample(3, p, kUp, f * scale, s))
            << "footprint " << f << " scale " << scale << " along " << along;
        EXPECT_NEAR(s.x, hits[j].shading().x, 1e-5f * (1.0f + std::abs(s.x)));
      }
  }
}

TEST(KeyframeReflections, TheOrderOfTheRecordsChangesNoResult) {
  // A cloud of records on two objects, kept in two orders: every point's shading the
  // same.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SecondaryHits hits;
  for (int k = 0; k < 3000; ++k) {
    const float v = 1.0f + 0.05f * u(rng);  // a smooth light: the records agree
    hits.push_back(
        hit({u(rng), 0, u(rng)}, 0.03f + 0.02f * u(rng), {v, v, v}, k % 2 ? 3u : 5u));
  }
  SecondaryHits shuffled = hits;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const KeyframeReflections a(hits), b(shuffled);
  int found = 0;
  for (int k = 0; k < 2000; ++k) {
    const V3f p(u(rng), 0.01f * u(rng), u(rng));
    const std::uint32_t id = k % 3 ? 3u : 5u;
    V3f sa, sb;
    const bool fa = a.sample(id, p, kUp, 0.04f, sa), fb = b.sample(id, p, kUp, 0.04f, sb);
    ASSERT_EQ(fa, fb);
    if (!fa) continue;
    ++found;
    // Sums in another order may differ in their last bits; the records taken are the
    // same, so the means agree to a float's rounding.
    EXPECT_NEAR(sa.x, sb.x, 1e-5f);
    EXPECT_NEAR(sa.z, sb.z, 1e-5f);
  }
  EXPECT_GT(found, 1800);  // the cloud is dense: nearly every point has records
  EXPECT_LE(a.bytes(), KeyframeReflections::bytes_for(hits.size()));
}

TEST(KeyframeReflections, ALargeTableFindsWhatEveryRecordWithinReachGives) {
  // Twenty thousand records over 4 m^2 of floor, of two objects, a footprint of about
  // 3 cm (levels within one of a 3 cm point's): most of the cells a point asks hold
  // nothing (the occupancy bits keep them from the table). Each point's shading against
  // the rule written out over every record: of its object, on its side, within the
  // record's footprint, weighed by the tent; at least two, agreeing within a tenth.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SecondaryHits hits;
  for (int k = 0; k < 20000; ++k) {
    const float v = 1.0f + 0.15f * u(rng);  // some agree within a tenth, some do not
    const V3f n = k % 7 ? kUp : V3f(0.2f, 0.98f, 0).normalized();  // another side
    hits.push_back(hit({2.0f * u(rng), 0.002f * u(rng), 2.0f * u(rng)},
                       0.02f + 0.02f * u(rng), {v, v, 0.5f * v}, k % 3 ? 3u : 5u, n));
  }
  const KeyframeReflections r(hits);
  int found = 0, missed = 0;
  for (int k = 0; k < 4000; ++k) {
    // Inside the floor and beyond its edges (where no cell holds anything).
    const V3f p(2.4f * u(rng) - 0.2f, 0.001f, 2.4f * u(rng) - 0.2f);
    const std::uint32_t id = k % 4 ? 3u : 5u;
    V3f sum(0, 0, 0);
    float weight = 0, lo = std::numeric_limits<float>::infinity(), hi = -lo;
    int count = 0;
    for (const SecondaryHit& h : hits) {
      // The records as the table holds them (half floats).
      const SecondaryHit kept(h.position, h.normal(), h.id, h.footprint, h.shading());
      if (kept.id != id ||
          !(kept.normal().dot(kUp) >= KeyframeReflections::kMinNormalCosine))
        continue;
      const float d = (kept.position - p).length();
      if (!(d < kept.footprint)) continue;
      const float w = 1.0f - d / kept.footprint;
      const V3f value = kept.shading();
      sum += value * w;
      weight += w;
      lo = std::min(lo, value.x + value.y + value.z);
      hi = std::max(hi, value.x + value.y + value.z);
      ++count;
    }
    const bool expected = count >= KeyframeReflections::kMinRecords && weight > 0.0f &&
                          !(hi - lo > KeyframeReflections::kMaxRange * hi);
    V3f s;
    const bool got = r.sample(id, p, kUp, 0.03f, s);
    ASSERT_EQ(got, expected) << "point " << k << ": " << count << " records";
    if (!got) {
      ++missed;
      continue;
    }
    ++found;
    EXPECT_NEAR(s.x, sum.x / weight, 1e-5f);
    EXPECT_NEAR(s.z, sum.z / weight, 1e-5f);
  }
  EXPECT_GT(found, 400);  // both outcomes are tried
  EXPECT_GT(missed, 400);
  EXPECT_LE(r.bytes(), KeyframeReflections::bytes_for(hits.size()));
}

TEST(KeyframeReflections, CellsComputedOnceGiveTheSameShadingBitForBit) {
  // Records of many sizes on two objects; points of known footprints sampled through
  // their cells (as a caller that samples two keyframes at one point does) and through
  // the footprint: the same answer, bit for bit, and the same as prefetching changes
  // nothing. A footprint not known has no cells: every level is searched instead.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SecondaryHits hits;
  for (int k = 0; k < 4000; ++k) {
    const float v = 1.0f + 0.08f * u(rng);
    const float f = 0.005f * std::pow(40.0f, u(rng));  // 5 mm to 20 cm
    const V3f n = V3f(0.05f * (u(rng) - 0.5f), 1, 0.05f * (u(rng) - 0.5f)).normalized();
    hits.push_back(
        hit({u(rng), 0.02f * u(rng), u(rng)}, f, {v, v, 0.5f * v}, k % 3 ? 3u : 5u, n));
  }
  const KeyframeReflections r(hits);
  int found = 0;
  for (int k = 0; k < 3000; ++k) {
    const V3f p(u(rng), 0.02f * u(rng), u(rng));
    const float f = 0.005f * std::pow(40.0f, u(rng));
    const std::uint32_t id = k % 4 ? 3u : 5u;
    KeyframeReflections::Cells cells;
    ASSERT_TRUE(KeyframeReflections::cells_around(p, f, cells));
    r.prefetch(cells);
    V3f by_footprint(-1, -1, -1), by_cells(-1, -1, -1);
    const bool a = r.sample(id, p, kUp, f, by_footprint);
    const bool b = r.sample(id, cells, p, kUp, by_cells);
    ASSERT_EQ(a, b) << k;
    EXPECT_EQ(std::memcmp(&by_footprint, &by_cells, sizeof(V3f)), 0) << k;
    found += a;
  }
  EXPECT_GT(found, 300);  // the comparison saw shaded points, not only misses
  KeyframeReflections::Cells cells;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(KeyframeReflections::cells_around({0.5f, 0, 0.5f}, 0.0f, cells));
  EXPECT_FALSE(KeyframeReflections::cells_around({0.5f, 0, 0.5f}, nan, cells));
  EXPECT_FALSE(KeyframeReflections::cells_around({0.5f, 0, 0.5f}, inf, cells));
  EXPECT_FALSE(KeyframeReflections::cells_around({nan, 0, 0.5f}, 0.05f, cells));
  // A footprint not known: the point still finds the records around it on any level.
  const KeyframeReflections pair(
      {hit({0, 0, 0}, 0.1f, {1, 1, 1}), hit({0.1f, 0, 0}, 0.1f, {1, 1, 1})});
  V3f s;
  EXPECT_TRUE(pair.sample(3, {0.05f, 0, 0}, kUp, 0.0f, s));
  EXPECT_NEAR(s.x, 1.0f, 1e-4f);
}

// The atrium's frame 104 traced with its reflections kept: the frame is the same as
// without, the records the same for 1 and 2 threads, on the mirror and glass and what
// they show, and no more than the cap.
TEST(KeyframeReflections, TheTracerKeepsTheSameRecordsForAnyThreadCount) {
  const Scene scene = make_atrium();
  const CameraPath path = atrium_path();
  const int w = 96, h = 72;
  TraceOptions one;
  one.threads = 1;
  one.light_samples = 8;
  one.secondary_light_samples = 8;
  one.indirect_rays = 8;
  TraceOptions two = one;
  two.threads = 2;
  const Tracer t1(scene, one), t2(scene, two);
  const Camera cam = path.pose(104).camera(w, h);
  Frame plain(104, cam), f1(104, cam), f2(104, cam);
  t1.trace(plain);
  SecondaryHits h1, h2;
  t1.trace(f1, &h1);
  t2.trace(f2, &h2);
  EXPECT_EQ(std::memcmp(plain.color.data(), f1.color.data(), plain.color.bytes()), 0);
  EXPECT_EQ(std::memcmp(f1.color.data(), f2.color.data(), f1.color.bytes()), 0);
  ASSERT_EQ(h1.size(), h2.size());
  ASSERT_GT(h1.size(), 100u);
  std::size_t on_mirrors = 0;
  for (std::size_t k = 0; k < h1.size(); ++k) {
    ASSERT_EQ(std::memcmp(&h1[k], &h2[k], sizeof(SecondaryHit)), 0) << k;
    const MaterialClass c = scene.materials[scene.objects[h1[k].id - 1].material].kind;
    on_mirrors += c == MaterialClass::Mirror || c == MaterialClass::Glass;
    EXPECT_TRUE(c != MaterialClass::Glossy && c != MaterialClass::Emissive);
    EXPECT_GT(h1[k].footprint, 0.0f);
  }
  EXPECT_GT(on_mirrors, 0u);         // their faint diffuse parts
  EXPECT_LT(on_mirrors, h1.size());  // and the diffuse points they show
  SecondaryHits capped;
  t2.trace(f2, &capped, 50);
  ASSERT_EQ(capped.size(), 50u);
  EXPECT_EQ(std::memcmp(capped.data(), h1.data(), 50 * sizeof(SecondaryHit)), 0);
  SecondaryHits none(3);
  t1.trace(f1, &none, 0);
  EXPECT_TRUE(none.empty());
  // At most two a pixel.
  EXPECT_LE(h1.size(), 2u * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
}

}  // namespace
}  // namespace wt
