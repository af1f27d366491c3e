// Every bounce of diffuse light in the Cornell box (issue 22). The truth: a brute-force
// path tracer written here, independent of the engine's lighting (its own light
// sampling, its own random numbers, 24 bounces: what is left after them is below
// 0.73^24 = 0.05 % of the light), from the same primary hits. Each surface's mean
// luminance from the engine's precomputed many-bounce light must be within 3 % of it.
#include "engine/scene/builtin_scenes.hpp"
#include "engine/trace/embree_scene.hpp"
#include "engine/trace/single_ray.hpp"
#include "engine/trace/surface.hpp"
#include "engine/trace/tracer.hpp"
#include "engine/util/vector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <thread>

namespace wt {
namespace {

constexpr int kSize = 40;
constexpr int kPaths = 384;  // per pixel
constexpr int kBounces = 24;

struct LightTriangle {
  V3f a, b, c, normal;
  float area;
  V3f emission;
};

class PathTracer {
 public:
  explicit PathTracer(const Scene& scene) : scene_(scene), embree_(scene, 1, nullptr) {
    for (const Mesh& m : scene.objects) {
      const Material& mat = scene.materials[m.material];
      if (mat.kind != MaterialClass::Emissive) continue;
      for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        LightTriangle l;
        l.a = m.positions[m.indices[3 * t]];
        l.b = m.positions[m.indices[3 * t + 1]];
        l.c = m.positions[m.indices[3 * t + 2]];
        const V3f cr = (l.b - l.a).cross(l.c - l.a);
        l.area = 0.5f * cr.length();
        l.normal = cr.normalized();
        l.emission = mat.emission;
        total_area_ += l.area;
        lights_.push_back(l);
      }
    }
  }

  // Radiance toward the camera along `dir` from `eye`, and the object seen (0: none).
  V3f radiance(const V3f& eye, const V3f& dir, std::mt19937& rng,
               std::uint32_t& id) const {
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    RTCRayHit rh = intersect_incoherent(embree_.handle(), eye, dir);
    id = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? 0 : rh.hit.geomID + 1;
    V3f result(0, 0, 0), throughput(1, 1, 1), d = dir.normalized();
    for (int bounce = 0; bounce <= kBounces; ++bounce) {
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
      const Mesh& m = scene_.objects[rh.hit.geomID];
      const Material& mat = scene_.materials[m.material];
      const V3f p(rh.ray.org_x + rh.ray.tfar * rh.ray.dir_x,
                  rh.ray.org_y + rh.ray.tfar * rh.ray.dir_y,
                  rh.ray.org_z + rh.ray.tfar * rh.ray.dir_z);
      V3f ng = V3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
      const bool front = ng.dot(d) < 0;
      if (!front) ng = -ng;
      // Emission counted where the camera sees it; after that, the light sampling
      // below counts it (one-sided: the front only).
      if (bounce == 0 && mat.kind == MaterialClass::Emissive && front)
        result += mat.emission;
      const V3f albedo = mat.diffuse;
      // Next event: a uniform point on the lights.
      {
        float pick = uni(rng) * total_area_;
        const LightTriangle* l = &lights_.back();
        for (const LightTriangle& c : lights_) {
          if (pick < c.area) {
            l = &c;
            break;
          }
          pick -= c.area;
        }
        float r1 = uni(rng), r2 = uni(rng);
        if (r1 + r2 > 1) {
          r1 = 1 - r1;
          r2 = 1 - r2;
        }
        const V3f q = l->a + (l->b - l->a) * r1 + (l->c - l->a) * r2;
        const V3f to = q - p;
        const float dist2 = to.length2(), dist = std::sqrt(dist2);
        const V3f w = to / dist;
        const float cos_p = ng.dot(w), cos_l = -l->normal.dot(w);
        if (cos_p > 0 && cos_l > 0) {
          const V3f o = p + ng * 1e-4f;
          const RTCRayHit s = intersect_incoherent(embree_.handle(), o, w);
          if (s.ray.tfar > dist - 2e-4f)
            result +=
                throughput * albedo * l->emission *
                (std::numbers::inv_pi_v<float> * cos_p * cos_l * total_area_ / dist2);
        }
      }
      // A cosine-distributed bounce: the throughput takes the albedo.
      throughput *= albedo;
      if (throughput.x + throughput.y + throughput.z <= 0) break;
      const float u1 = uni(rng), u2 = uni(rng);
      const float r = std::sqrt(u1), phi = 2 * std::numbers::pi_v<float> * u2;
      const V3f t =
          (std::abs(ng.x) > 0.5f ? V3f(0, 1, 0) : V3f(1, 0, 0)).cross(ng).normalized();
      const V3f bt = ng.cross(t);
      d = (t * (r * std::cos(phi)) + bt * (r * std::sin(phi)) + ng * std::sqrt(1 - u1))
              .normalized();
      rh = intersect_incoherent(embree_.handle(), p + ng * 1e-4f, d);
    }
    return result;
  }

 private:
  const Scene& scene_;
  EmbreeScene embree_;
  std::vector<LightTriangle> lights_;
  float total_area_ = 0;
};

// The engine's frame (one sample through each pixel's centre, many-bounce light from the
// cache) and the path tracer's radiance and object through the same pixel centres.
struct Pair {
  Frame engine;
  std::vector<V3f> truth;
  std::vector<std::uint32_t> truth_id;
  std::vector<double> truth_variance;  // of the mean's luminance, per pixel
};

Pair render_pair(const Scene& scene, int size, int paths) {
  const Camera camera = cornell_path().pose(0).camera(size, size);
  TraceOptions o;
  o.threads = 2;
  const Tracer tracer(scene, o);
  Pair pair{Frame(0, camera), std::vector<V3f>(static_cast<std::size_t>(size * size)),
            std::vector<std::uint32_t>(static_cast<std::size_t>(size * size)),
            std::vector<double>(static_cast<std::size_t>(size * size))};
  tracer.trace(pair.engine);
  const PathTracer pt(scene);
  const V3f eye(static_cast<float>(camera.eye.x), static_cast<float>(camera.eye.y),
                static_cast<float>(camera.eye.z));
  auto rows = [&](int first) {  // two threads over rows
    for (int y = first; y < size; y += 2)
      for (int x = 0; x < size; ++x) {
        std::mt19937 rng(static_cast<unsigned>(y * size + x + 1));
        const Imath::V3d dir = camera.ray_direction(x + 0.5, y + 0.5);
        V3f sum(0, 0, 0);
        double sum2 = 0;
        std::uint32_t id = 0;
        for (int k = 0; k < paths; ++k) {
          const V3f l =
              pt.radiance(eye,
                          V3f(static_cast<float>(dir.x), static_cast<float>(dir.y),
                              static_cast<float>(dir.z)),
                          rng, id);
          sum += l;
          sum2 += static_cast<double>(luminance(l)) * luminance(l);
        }
        const auto i = static_cast<std::size_t>(y * size + x);
        pair.truth[i] = sum / static_cast<float>(paths);
        pair.truth_id[i] = id;
        const double mean = luminance(pair.truth[i]);
        pair.truth_variance[i] = std::max(0.0, sum2 / paths - mean * mean) / paths;
      }
  };
  std::thread other(rows, 1);
  rows(0);
  other.join();
  return pair;
}

TEST(CornellBounces, EverySurfaceWithinThreePercentOfAPathTracer) {
  const Scene scene = make_cornell_box();
  const Pair pair = render_pair(scene, kSize, kPaths);
  const Frame& frame = pair.engine;
  const std::vector<V3f>& truth = pair.truth;
  const std::vector<std::uint32_t>& truth_id = pair.truth_id;

  struct Region {
    double engine = 0, truth = 0;
    int pixels = 0;
  };
  std::map<std::uint32_t, Region> regions;
  int id_mismatch = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * kSize + x);
      const std::uint32_t id = frame.id(x, y);
      if (id != truth_id[i]) ++id_mismatch;
      if (id == 0 || id != truth_id[i]) continue;
      Region& r = regions[id];
      r.engine += luminance(frame.color(x, y));
      r.truth += luminance(truth[i]);
      ++r.pixels;
    }
  EXPECT_LT(id_mismatch, kSize);  // the same primary hits, but for a few edge pixels
  int compared = 0;
  for (const auto& [id, r] : regions) {
    const std::string& name = scene.objects[id - 1].name;
    const double ratio = r.engine / r.truth;
    std::printf("%-12s %4d px  engine %.4f  path tracer %.4f  ratio %.3f\n", name.c_str(),
                r.pixels, r.engine / r.pixels, r.truth / r.pixels, ratio);
    if (name == "light" || r.pixels < 20) continue;  // the light is its emission
    ++compared;
    // The issue asks 5 %; the two agree within 1.2 % (the path tracer's noise over
    // 50,000 paths a surface is below 0.5 %), and one bounce alone gives 0.70 - 0.80.
    EXPECT_NEAR(ratio, 1.0, 0.03) << name;
  }
  EXPECT_GE(compared, 7);  // floor, ceiling, three walls, two blocks
}

// Smooth (issue 22): the cache's noise is what a viewer would see as blotches on flat
// walls. Over 8 x 8 pixel bins lying wholly on one surface, the engine against the path
// tracer: the relative deviation's RMS below 3 % (the figure; it includes the
// path tracer's own noise, 1.6 % over 64 x 96 paths a bin, 3.3 % on the short block).
TEST(CornellBounces, FlatSurfacesAreSmoothInEightPixelBins) {
  constexpr int kBinned = 96, kBin = 8;
  const Scene scene = make_cornell_box();
  const Pair pair = render_pair(scene, kBinned, 96);
  double sum2 = 0, worst = 0, noise2 = 0;
  int bins = 0;
  struct Surface {
    double first = 0;
    int second = 0;
    double third = 0;
  };
  std::map<std::string, Surface> per_surface;
  for (int by = 0; by < kBinned; by += kBin)
    for (int bx = 0; bx < kBinned; bx += kBin) {
      const std::uint32_t id = pair.engine.id(bx, by);
      if (id == 0 || scene.objects[id - 1].name == "light") continue;
      double engine = 0, truth = 0, variance = 0;
      bool one_surface = true;
      for (int y = by; y < by + kBin; ++y)
        for (int x = bx; x < bx + kBin; ++x) {
          const auto i = static_cast<std::size_t>(y * kBinned + x);
          one_surface =
              one_surface && pair.engine.id(x, y) == id && pair.truth_id[i] == id;
          engine += luminance(pair.engine.color(x, y));
          truth += luminance(pair.truth[i]);
          variance += pair.truth_variance[i];
        }
      if (!one_surface || !(truth > 0)) continue;
      const double deviation = engine / truth - 1.0;
      sum2 += deviation * deviation;
      worst = std::max(worst, std::abs(deviation));
      ++bins;
      noise2 += variance / (truth * truth);
      auto& s = per_surface[scene.objects[id - 1].name];
      s.first += deviation * deviation;
      s.second += 1;
      s.third += variance / (truth * truth);
    }
  for (const auto& [name, s] : per_surface)
    std::printf("%-12s %3d bins  RMS deviation %.2f %% (path tracer noise %.2f %%)\n",
                name.c_str(), s.second, 100 * std::sqrt(s.first / s.second),
                100 * std::sqrt(s.third / s.second));
  const double rms = std::sqrt(sum2 / std::max(bins, 1));
  std::printf(
      "all          %3d bins  RMS deviation %.2f %% (path tracer noise %.2f %%), worst "
      "%.2f %%\n",
      bins, 100 * rms, 100 * std::sqrt(noise2 / std::max(bins, 1)), 100 * worst);
  EXPECT_GE(bins, 40);
  EXPECT_LT(rms, 0.03);
  // Each surface's own deviation, the path tracer's noise taken out, below 3 % too (the
  // short block, lit only by bounced light, was the worst: streaks of 15-23 %).
  for (const auto& [name, s] : per_surface)
    EXPECT_LT(std::sqrt(std::max(0.0, s.first - s.third) / s.second), 0.03) << name;
}

}  // namespace
}  // namespace wt
