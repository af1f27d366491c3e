#include "engine/trace/indirect_light.hpp"

#include "engine/texture/pattern.hpp"
#include "engine/trace/sampling.hpp"
#include "engine/trace/single_ray.hpp"
#include "engine/util/error.hpp"
#include "engine/util/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>

namespace wt {

namespace {
// Lattice cell edge as a share of the scene's diagonal, and its most cells per edge.
constexpr float kCellShare = 1.0f / 64.0f;
constexpr std::uint32_t kMaxCells = 32;
// At most this many gather rays and shadow rays in all, so that set-up stays a few
// seconds on scenes of a million points: the light that is gathered is smooth, and needs
// fewer shadow samples than the direct light of a pixel.
constexpr std::size_t kRayBudget = 6'000'000;
constexpr std::size_t kShadowBudget = 16'000'000;
constexpr int kMaxShadowSamples = 16;
// The later bounces reuse at most this many of the first bounce's hits (8 bytes each).
constexpr std::size_t kHitBudget = 2'000'000;
// Bounces stop when one adds less than this share of the indirect light (the rest of a
// geometric series of ratio r is r / (1 - r) times the last term: at albedo 0.8, 0.4 %).
constexpr double kConvergence = 1e-3;
constexpr int kMaxBounces = 64;
// The bin of the smoothing of the gathered light, in lattice cells: one at 64 rays a
// point, wider as fewer rays make the gather noisier (its noise falls as 1 / sqrt(rays),
// a bin's as 1 / its width), at most 3.
float smoothing_cells(std::uint32_t rays) {
  return std::clamp(std::sqrt(64.0f / static_cast<float>(std::max(rays, 1u))), 1.0f,
                    3.0f);
}

// A gather ray's hit: the triangle, numbered across the scene's objects (the high bit:
// seen from its back), and the hit's barycentrics in 16-bit fixed point (the later
// bounces interpolate smooth light: 1/65535 of a triangle is plenty);
// triangle_side = kNoHit for a ray that left the scene.
struct GatherHit {
  std::uint32_t triangle_side = 0xFFFFFFFFu;
  std::uint16_t u = 0, v = 0;
};
constexpr std::uint32_t kBackBit = 0x80000000u;
constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;

std::uint16_t to_fixed(float x) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 65535.0f));
}

// A fixed pseudo-random point of [0, 1)^2 for work item i (a 64-bit mix, no state).
Imath::V2f point_shift(std::size_t i) {
  std::uint64_t z = static_cast<std::uint64_t>(i) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return {static_cast<float>(z >> 40) * 0x1p-24f,
          static_cast<float>((z >> 16) & 0xFFFFFFu) * 0x1p-24f};
}

// The first rays of each point whose hits are kept, so that they fit kHitBudget: all n,
// or a power of two (a whole net of the sequence).
std::uint32_t kept_hits_per_point(std::size_t items, std::uint32_t n) {
  const std::size_t per_item =
      std::max<std::size_t>(1, kHitBudget / std::max<std::size_t>(1, items));
  if (per_item >= n) return n;
  std::uint32_t kept = 1;
  while (2 * static_cast<std::size_t>(kept) <= per_item) kept *= 2;
  return kept;
}

// Index of lattice point (i, j), i along the triangle's second vertex, j along its third,
// i + j <= n: row j holds n + 1 - j points.
std::size_t lattice_index(std::uint32_t n, std::uint32_t i, std::uint32_t j) {
  return static_cast<std::size_t>(j) * (n + 1) -
         static_cast<std::size_t>(j) * (j - 1) / 2 + i;
}

// A point of an object's list (its vertices, then its lattices): where its rays leave.
struct PointRef {
  V3f position, normal;
};

// Where a point's rays leave from: a hair inside its triangles. A point on the edge of a
// closed box lies in the plane of the wall beside it, and its rays toward that wall
// would start on it and pass through (a dark band along every edge and corner).
V3f nudged(const V3f& p, const V3f& toward) {
  const float scale = std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const float len = toward.length();
  return len > 1e-3f ? p + toward * (8e-5f * scale / len) : p;
}

// The value at barycentrics (u, v) of triangle prim, on one side.
V3f interpolate(const Mesh& m, const IndirectLight::Store& store,
                const std::vector<V3f>& values, std::uint32_t prim, float u, float v,
                bool back) {
  const std::size_t side = back ? 1 : 0;
  const std::uint32_t n = store.cells[prim];
  if (n <= 1) {
    const std::uint32_t* t = &m.indices[3 * static_cast<std::size_t>(prim)];
    return values[2 * t[0] + side] * (1.0f - u - v) + values[2 * t[1] + side] * u +
           values[2 * t[2] + side] * v;
  }
  const std::size_t base = m.positions.size() + store.offset[prim];
  auto at = [&](std::uint32_t i, std::uint32_t j) -> const V3f& {
    return values[2 * (base + lattice_index(n, i, j)) + side];
  };
  const float nf = static_cast<float>(n);
  const float a = std::clamp(u, 0.0f, 1.0f) * nf, b = std::clamp(v, 0.0f, 1.0f) * nf;
  auto i = static_cast<std::uint32_t>(std::min(a, nf - 1.0f)),
       j = static_cast<std::uint32_t>(std::min(b, nf - 1.0f));
  if (i + j > n - 1) {  // rounding past the hypotenuse
    if (i > 0)
      --i;
    else
      --j;
  }
  float fa = a - static_cast<float>(i), fb = b - static_cast<float>(j);
  if (fa + fb <= 1.0f || i + j + 2 > n) {
    const float s = fa + fb;
    if (s > 1.0f) {
      fa /= s;
      fb /= s;
    }
    return at(i, j) * (1.0f - fa - fb) + at(i + 1, j) * fa + at(i, j + 1) * fb;
  }
  return at(i + 1, j + 1) * (fa + fb - 1.0f) + at(i, j + 1) * (1.0f - fa) +
         at(i + 1, j) * (1.0f - fb);
}
}  // namespace

// Lattice cells per edge of a triangle whose longest edge is `longest`.
// Edges of overflowing size (a triangle 1e30 across: its length and the scene's diagonal
// are both +inf) give NaN, which std::clamp passes through and whose conversion to an
// integer is undefined (0xFFFFFFFF with AVX-512's vcvttss2usi: a lattice of 2^63 points).
std::uint32_t lattice_cells(float longest, float cell) {
  const float n = std::ceil(longest / cell);
  if (!(n > 1.0f)) return 1;
  return n < static_cast<float>(kMaxCells) ? static_cast<std::uint32_t>(n) : kMaxCells;
}

namespace {
struct StoreSize {
  std::size_t points = 0, triangles = 0, largest = 0;
};

StoreSize store_size(const Scene& scene) {
  const float cell = std::max(scene.bounds().size().length() * kCellShare, 1e-6f);
  StoreSize z;
  for (const Mesh& m : scene.objects) {
    std::size_t object_points = m.positions.size();
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const std::uint32_t* idx = &m.indices[3 * t];
      const V3f &p0 = m.positions[idx[0]], &p1 = m.positions[idx[1]],
                &p2 = m.positions[idx[2]];
      const std::uint32_t n = lattice_cells(
          std::max({(p1 - p0).length(), (p2 - p1).length(), (p0 - p2).length()}), cell);
      if (n > 1) object_points += lattice_index(n, 0, n) + 1;
    }
    z.points += object_points;
    z.triangles += m.triangle_count();
    z.largest = std::max(z.largest, object_points);
  }
  return z;
}
}  // namespace

std::size_t IndirectLight::stored_bytes(const Scene& scene) {
  const StoreSize z = store_size(scene);
  // Two values a point (vectors sized exactly), two counters a triangle.
  return z.points * 2 * sizeof(V3f) + z.triangles * 2 * sizeof(std::uint32_t);
}

std::size_t IndirectLight::setup_bytes(const Scene& scene, int rays_per_point) {
  const StoreSize z = store_size(scene);
  // Per point: two values kept and, while building, two more copies of them (the direct
  // light while gathering the first bounce, with the point list; the first bounce and
  // the next one while iterating), and two work items; the kept hits, at least one per
  // work item; each object's vertex directions while its points are made.
  const std::size_t items = 2 * z.points;
  const auto rays = static_cast<std::size_t>(std::max(rays_per_point, 8));
  const std::size_t hits = std::min(items * rays, std::max(kHitBudget, items));
  // Then, one object at a time, the smoothing: its points, the smoothed values and the
  // bins (a hash map node holds a key, a bin of 28 bytes, a link and a cached hash; a
  // bucket pointer each; at most one bin a point).
  const std::size_t smoothing = z.largest * (sizeof(PointRef) + 2 * sizeof(V3f) + 96);
  return z.points * (2 * sizeof(V3f) * 3 + 2 * 8) +
         z.triangles * 3 * sizeof(std::uint32_t) + z.largest * sizeof(V3f) +
         hits * sizeof(GatherHit) + smoothing;
}

namespace {
// An object's points in the order of its values: its vertices, each nudged toward the
// centres of the triangles it belongs to, then every lattice in triangle order.
std::vector<PointRef> make_points(const Mesh& m, const IndirectLight::Store& st) {
  std::vector<PointRef> pts;
  pts.reserve(m.positions.size() + st.lattice_points);
  {
    std::vector<V3f> toward(m.positions.size(), V3f(0, 0, 0));
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const std::uint32_t* idx = &m.indices[3 * t];
      const V3f c =
          (m.positions[idx[0]] + m.positions[idx[1]] + m.positions[idx[2]]) / 3.0f;
      for (int k = 0; k < 3; ++k) {
        const V3f d = c - m.positions[idx[k]];
        if (d.length() > 0) toward[idx[k]] += d.normalized();
      }
    }
    for (std::size_t v = 0; v < m.positions.size(); ++v)
      pts.push_back({nudged(m.positions[v], toward[v]), m.normals[v]});
  }
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t n = st.cells[t];
    if (n <= 1) continue;
    const std::uint32_t* idx = &m.indices[3 * t];
    const V3f &p0 = m.positions[idx[0]], &p1 = m.positions[idx[1]],
              &p2 = m.positions[idx[2]];
    const V3f &n0 = m.normals[idx[0]], &n1 = m.normals[idx[1]], &n2 = m.normals[idx[2]];
    for (std::uint32_t j = 0; j <= n; ++j)
      for (std::uint32_t i = 0; i + j <= n; ++i) {  // lattice_index(n, i, j) order
        const float u = static_cast<float>(i) / static_cast<float>(n),
                    v = static_cast<float>(j) / static_cast<float>(n);
        V3f nrm = n0 * (1.0f - u - v) + n1 * u + n2 * v;
        nrm = nrm.length() > 0 ? nrm.normalized() : n0;
        const V3f at = p0 * (1.0f - u - v) + p1 * u + p2 * v;
        pts.push_back({nudged(at, (p0 + p1 + p2) / 3.0f - at), nrm});
      }
  }
  return pts;
}

// The gather's noise, averaged over neighbouring points. The object's points are binned
// in a grid of `cell` metres, apart by the axis their normal is closest to (with its
// sign: surfaces facing apart never mix, and a crease's two sides fall in different
// bins); each point then takes the trilinear blend of the means of the 8 bins around it
// (the same facing), a tent a cell wide each way. Linear in the points: dense meshes cost
// no more per point than a wall's lattice. Indirect light varies slowly, except across a
// crease, which the facings keep apart.
void smooth(const std::vector<PointRef>& pts, float cell, std::vector<V3f>& values) {
  if (pts.size() < 2 || !(cell > 0)) return;
  const float inv = 1.0f / cell;
  auto facing = [](const V3f& n) {
    const float ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
    if (ax >= ay && ax >= az) return n.x >= 0 ? 0 : 1;
    if (ay >= az) return n.y >= 0 ? 2 : 3;
    return n.z >= 0 ? 4 : 5;
  };
  // Bin coordinates relative to the object's first point, so that they stay small.
  const V3f origin = pts[0].position;
  struct Bin {
    V3f sum[2] = {V3f(0, 0, 0), V3f(0, 0, 0)};
    float count = 0;
  };
  std::unordered_map<std::uint64_t, Bin> bins;
  bins.reserve(pts.size() / 4 + 16);
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z, int f) {
    const auto u = [](std::int64_t c) {
      return static_cast<std::uint64_t>(
          std::clamp<std::int64_t>(c + (1 << 19), 0, (1 << 20) - 1));
    };
    return (u(x) << 43) | (u(y) << 23) | (u(z) << 3) | static_cast<std::uint64_t>(f);
  };
  auto grid = [&](const V3f& p, float shift) {
    const V3f g = (p - origin) * inv - V3f(shift, shift, shift);
    return V3f(std::clamp(g.x, -4e5f, 4e5f), std::clamp(g.y, -4e5f, 4e5f),
               std::clamp(g.z, -4e5f, 4e5f));
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const V3f g = grid(pts[i].position, 0.0f);
    Bin& b = bins[key(static_cast<std::int64_t>(std::floor(g.x)),
                      static_cast<std::int64_t>(std::floor(g.y)),
                      static_cast<std::int64_t>(std::floor(g.z)), facing(pts[i].normal))];
    b.sum[0] += values[2 * i];
    b.sum[1] += values[2 * i + 1];
    b.count += 1;
  }
  std::vector<V3f> out(values.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    // Bin centres lie at half-integers: the 8 around the point, and its place among them.
    const V3f g = grid(pts[i].position, 0.5f);
    const auto x0 = static_cast<std::int64_t>(std::floor(g.x)),
               y0 = static_cast<std::int64_t>(std::floor(g.y)),
               z0 = static_cast<std::int64_t>(std::floor(g.z));
    const float fx = g.x - static_cast<float>(x0), fy = g.y - static_cast<float>(y0),
                fz = g.z - static_cast<float>(z0);
    const int f = facing(pts[i].normal);
    V3f sum[2] = {V3f(0, 0, 0), V3f(0, 0, 0)};
    float weight = 0;
    for (int c = 0; c < 8; ++c) {
      const auto it = bins.find(key(x0 + (c & 1), y0 + ((c >> 1) & 1), z0 + (c >> 2), f));
      if (it == bins.end()) continue;
      const float w = ((c & 1) ? fx : 1 - fx) * (((c >> 1) & 1) ? fy : 1 - fy) *
                      ((c >> 2) ? fz : 1 - fz);
      if (!(w > 0)) continue;
      // A bin's mean, weighted by how close it is.
      sum[0] += it->second.sum[0] * (w / it->second.count);
      sum[1] += it->second.sum[1] * (w / it->second.count);
      weight += w;
    }
    out[2 * i] = weight > 0 ? sum[0] / weight : values[2 * i];
    out[2 * i + 1] = weight > 0 ? sum[1] / weight : values[2 * i + 1];
  }
  values = std::move(out);
}
}  // namespace

namespace {
// Every object's store (its lattices) from the geometry alone; its points into points.
void lay_out(const Scene& scene, float cell, std::vector<IndirectLight::Store>& stores,
             std::vector<std::vector<PointRef>>& points) {
  stores.resize(scene.objects.size());
  points.resize(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    IndirectLight::Store& st = stores[o];
    const Mesh& m = scene.objects[o];
    st.cells.resize(m.triangle_count());
    st.offset.resize(m.triangle_count());
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const std::uint32_t* idx = &m.indices[3 * t];
      const V3f &p0 = m.positions[idx[0]], &p1 = m.positions[idx[1]],
                &p2 = m.positions[idx[2]];
      const std::uint32_t n = lattice_cells(
          std::max({(p1 - p0).length(), (p2 - p1).length(), (p0 - p2).length()}), cell);
      st.cells[t] = n;
      if (n <= 1) continue;
      st.offset[t] = static_cast<std::uint32_t>(st.lattice_points);
      st.lattice_points += lattice_index(n, 0, n) + 1;
    }
    points[o] = make_points(m, st);
  }
}

float cell_of(const Scene& scene) {
  return std::max(scene.bounds().size().length() * kCellShare, 1e-6f);
}
}  // namespace

IndirectLight::IndirectLight(const Scene& scene, Values stored) : scene_(scene) {
  std::vector<std::vector<PointRef>> points;
  lay_out(scene, cell_of(scene), stores_, points);
  if (stored.values.size() != scene.objects.size())
    throw Error("the stored indirect light has " + std::to_string(stored.values.size()) +
                " objects, the scene " + std::to_string(scene.objects.size()));
  for (std::size_t o = 0; o < points.size(); ++o) {
    if (stored.values[o].size() != 2 * points[o].size())
      throw Error("the stored indirect light of object " + std::to_string(o + 1) +
                  " has " + std::to_string(stored.values[o].size()) + " values, its " +
                  std::to_string(points[o].size()) + " points need twice as many");
    for (const V3f& v : stored.values[o])
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw Error("the stored indirect light of object " + std::to_string(o + 1) +
                    " holds a value that is not finite");
    points_ += points[o].size();
  }
  values_ = std::move(stored.values);
  rays_per_point_ = stored.rays_per_point;
  bounces_ = stored.bounces;
  last_change_ = stored.last_change;
}

IndirectLight::IndirectLight(const Scene& scene, RTCScene rtc, int rays_per_point,
                             int threads, const TextureMaps* maps)
    : scene_(scene) {
  const float cell = cell_of(scene);
  std::vector<std::vector<PointRef>> points;
  lay_out(scene, cell, stores_, points);
  values_.resize(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    values_[o].assign(2 * points[o].size(), V3f(0, 0, 0));
    points_ += points[o].size();
  }
  if (rays_per_point <= 0) return;

  // Work items: (object, point, side), split evenly over threads in fixed batches.
  // An item's values live at values_[object][slot], slot = 2 point + side.
  struct Item {
    std::uint32_t object;
    std::uint32_t slot;
    std::uint32_t point() const { return slot / 2; }
    bool back() const { return (slot & 1u) != 0; }
  };
  std::vector<Item> items;
  items.reserve(2 * points_);
  for (std::uint32_t o = 0; o < scene.objects.size(); ++o)
    for (std::uint32_t k = 0; k < points[o].size(); ++k) {
      items.push_back({o, 2 * k});
      items.push_back({o, 2 * k + 1});
    }
  // Each object's first triangle in the scene-wide numbering of the kept hits.
  std::vector<std::uint32_t> first_triangle(scene.objects.size() + 1, 0);
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    first_triangle[o + 1] =
        first_triangle[o] + static_cast<std::uint32_t>(scene.objects[o].triangle_count());
  constexpr int kBatch = 256;
  const int batches = static_cast<int>((items.size() + kBatch - 1) / kBatch);
  auto for_items = [&](auto&& f) {
    parallel_for(batches, threads, [&](int b) {
      const std::size_t end =
          std::min(items.size(), static_cast<std::size_t>(b + 1) * kBatch);
      for (std::size_t i = static_cast<std::size_t>(b) * kBatch; i < end; ++i)
        f(items[i]);
    });
  };

  // Pass 1: direct irradiance at every point, on both sides.
  const int shadow_samples = static_cast<int>(std::clamp<std::size_t>(
      kShadowBudget / std::max<std::size_t>(1, items.size()), 4, kMaxShadowSamples));
  const DirectLight direct(scene, rtc, shadow_samples);
  std::vector<std::vector<V3f>> direct_at(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    direct_at[o].assign(values_[o].size(), V3f(0, 0, 0));
  for_items([&](const Item& it) {
    const PointRef& p = points[it.object][it.point()];
    direct_at[it.object][it.slot] =
        direct.irradiance(p.position, it.back() ? -p.normal : p.normal);
  });

  // Pass 2: the first bounce, gathered from the direct light of what each point sees.
  // The hits of each point's first rays are kept (at most kHitBudget in all) for the
  // later bounces, which are smoother and need fewer rays. The directions follow a
  // (0, 2)-sequence, whose every prefix is well spread: the kept ones cover the whole
  // hemisphere (every other ray of a Hammersley set lies in one half of it).
  const auto n = static_cast<std::uint32_t>(
      std::clamp<std::size_t>(kRayBudget / std::max<std::size_t>(1, items.size()), 8,
                              static_cast<std::size_t>(rays_per_point)));
  rays_per_point_ = static_cast<int>(n);
  const std::uint32_t kept = kept_hits_per_point(items.size(), n);
  std::vector<GatherHit> hits(items.size() * kept);
  // The diffuse reflectance over pi of each object, as the gather weights it.
  std::vector<V3f> reflectance(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Material& m = scene.materials[scene.objects[o].material];
    V3f albedo = mean_albedo(m);
    if (maps && m.diffuse_map >= 0 && !scene.objects[o].texcoords.empty())
      albedo *= maps->mean(static_cast<std::size_t>(m.diffuse_map));
    reflectance[o] = albedo * std::numbers::inv_pi_v<float>;
  }
  for_items([&](const Item& it) {
    const PointRef& p = points[it.object][it.point()];
    const V3f nrm = it.back() ? -p.normal : p.normal;
    const V3f origin = offset_origin(p.position, nrm);
    GatherHit* kept_hits = &hits[static_cast<std::size_t>(&it - items.data()) * kept];
    // Each point's directions are the sequence shifted on the torus by a hash of the
    // point (Cranley-Patterson rotation): the same directions everywhere would make the
    // gather's error the same at neighbouring points, streaks that no bin averages out;
    // shifted, it differs from point to point and the interpolation averages it.
    const Imath::V2f shift = point_shift(static_cast<std::size_t>(&it - items.data()));
    V3f sum(0, 0, 0);
    for (std::uint32_t k = 0; k < n; ++k) {
      Imath::V2f u = sobol_02(k) + shift;
      u.x -= std::floor(u.x);
      u.y -= std::floor(u.y);
      const V3f d = cosine_hemisphere(u, nrm);
      const RTCRayHit rh = intersect_incoherent(rtc, origin, d);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      const Mesh& hm = scene.objects[rh.hit.geomID];
      const SurfacePoint hit =
          surface_at(scene, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, d);
      // The emission of what the ray sees is the direct light, counted per pixel; the
      // gather takes only the light that surfaces (emitters' fronts included) reflect.
      const V3f e = interpolate(hm, stores_[rh.hit.geomID], direct_at[rh.hit.geomID],
                                rh.hit.primID, rh.hit.u, rh.hit.v, hit.back_side);
      sum += reflectance[rh.hit.geomID] * e;
      if (k < kept)
        kept_hits[k] = {(first_triangle[rh.hit.geomID] + rh.hit.primID) |
                            (hit.back_side ? kBackBit : 0u),
                        to_fixed(rh.hit.u), to_fixed(rh.hit.v)};
    }
    // Cosine-weighted estimator of irradiance: pi times the mean radiance.
    values_[it.object][it.slot] =
        sum * (std::numbers::pi_v<float> / static_cast<float>(n));
  });
  direct_at = {};
  points = {};

  // Passes 3 and on: each further bounce gathers the indirect light of the last one over
  // the kept hits (Jacobi iteration of E = B1 + G E, which converges because every albedo
  // is below 1), until a bounce adds less than kConvergence of the light.
  std::vector<std::vector<V3f>> first = values_;
  std::vector<std::vector<V3f>> next = values_;
  const float weight = std::numbers::pi_v<float> / static_cast<float>(kept);
  std::vector<double> batch_change(static_cast<std::size_t>(batches)),
      batch_total(static_cast<std::size_t>(batches));
  bounces_ = 1;
  for (int bounce = 2; bounce <= kMaxBounces; ++bounce) {
    parallel_for(batches, threads, [&](int b) {
      const std::size_t end =
          std::min(items.size(), static_cast<std::size_t>(b + 1) * kBatch);
      double change = 0, total = 0;
      for (std::size_t i = static_cast<std::size_t>(b) * kBatch; i < end; ++i) {
        const Item& it = items[i];
        const GatherHit* h = &hits[i * kept];
        V3f sum(0, 0, 0);
        for (std::uint32_t j = 0; j < kept; ++j) {
          if (h[j].triangle_side == kNoHit) continue;
          const std::uint32_t triangle = h[j].triangle_side & ~kBackBit;
          const auto o = static_cast<std::size_t>(
              std::upper_bound(first_triangle.begin(), first_triangle.end(), triangle) -
              first_triangle.begin() - 1);
          constexpr float kFixed = 1.0f / 65535.0f;
          sum += reflectance[o] * interpolate(scene.objects[o], stores_[o], values_[o],
                                              triangle - first_triangle[o],
                                              h[j].u * kFixed, h[j].v * kFixed,
                                              (h[j].triangle_side & kBackBit) != 0);
        }
        const std::size_t slot = it.slot;
        const V3f v = first[it.object][slot] + sum * weight;
        const V3f& old = values_[it.object][slot];
        change += std::abs(v.x - old.x) + std::abs(v.y - old.y) + std::abs(v.z - old.z);
        total += std::abs(v.x) + std::abs(v.y) + std::abs(v.z);
        next[it.object][slot] = v;
      }
      batch_change[static_cast<std::size_t>(b)] = change;
      batch_total[static_cast<std::size_t>(b)] = total;
    });
    std::swap(values_, next);
    bounces_ = bounce;
    double change = 0, total = 0;  // summed in batch order: the same for any thread count
    for (int b = 0; b < batches; ++b) {
      change += batch_change[static_cast<std::size_t>(b)];
      total += batch_total[static_cast<std::size_t>(b)];
    }
    last_change_ = total > 0 ? change / total : 0.0;
    if (last_change_ < kConvergence) break;
  }
  first = {};
  next = {};
  hits = {};

  // The noise of a few rays a point, smoothed over the neighbours, object by object.
  const float radius = smoothing_cells(n) * cell;
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    smooth(make_points(scene.objects[o], stores_[o]), radius, values_[o]);
}

V3f IndirectLight::irradiance(const SurfacePoint& s) const {
  return interpolate(scene_.objects[s.object], stores_[s.object], values_[s.object],
                     s.primitive, s.u, s.v, s.back_side);
}

}  // namespace wt
