#include "engine/scene/builder.hpp"

#include <cmath>
#include <numbers>

namespace wt {

namespace {
constexpr float kPi = std::numbers::pi_v<float>;

std::uint32_t push_vertex(Mesh& m, V3f p, V3f n) {
  m.positions.push_back(p);
  m.normals.push_back(n.normalized());
  return static_cast<std::uint32_t>(m.positions.size() - 1);
}

void push_triangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A grid of (nu + 1) x (nv + 1) vertices from a position/normal function of (s, t) in
// [0, 1]^2, triangulated with counter-clockwise winding for increasing s then t.
template <class F>
void add_grid(Mesh& m, int nu, int nv, F&& at) {
  const auto first = static_cast<std::uint32_t>(m.positions.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      V3f p, n;
      at(static_cast<float>(i) / static_cast<float>(nu),
         static_cast<float>(j) / static_cast<float>(nv), p, n);
      push_vertex(m, p, n);
    }
  const auto row = static_cast<std::uint32_t>(nu + 1);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a =
          first + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      push_triangle(m, a, a + 1, a + row + 1);
      push_triangle(m, a, a + row + 1, a + row);
    }
}
}  // namespace

SceneBuilder::SceneBuilder(std::string name) { scene_.name = std::move(name); }

std::uint32_t SceneBuilder::add_material(Material m) {
  scene_.materials.push_back(std::move(m));
  return static_cast<std::uint32_t>(scene_.materials.size() - 1);
}

Mesh& SceneBuilder::add_object(std::string name, std::uint32_t material) {
  Mesh m;
  m.name = std::move(name);
  m.material = material;
  scene_.objects.push_back(std::move(m));
  return scene_.objects.back();
}

Scene SceneBuilder::finish() {
  scene_.validate();
  return std::move(scene_);
}

void add_quad(Mesh& m, V3f p0, V3f p1, V3f p2, V3f p3, int nu, int nv) {
  const V3f n = (p1 - p0).cross(p3 - p0).normalized();
  add_grid(m, nu, nv, [&](float s, float t, V3f& p, V3f& nn) {
    const V3f a = p0 + (p1 - p0) * s, b = p3 + (p2 - p3) * s;
    p = a + (b - a) * t;
    nn = n;
  });
}

void add_box(Mesh& m, V3f lo, V3f hi, float cell) {
  const V3f s = hi - lo;
  auto cells = [&](float len) {
    return std::max(1, static_cast<int>(std::ceil(len / cell)));
  };
  const V3f c000 = lo, c100{hi.x, lo.y, lo.z}, c010{lo.x, hi.y, lo.z},
            c110{hi.x, hi.y, lo.z};
  const V3f c001{lo.x, lo.y, hi.z}, c101{hi.x, lo.y, hi.z}, c011{lo.x, hi.y, hi.z},
      c111 = hi;
  add_quad(m, c001, c101, c111, c011, cells(s.x), cells(s.y));  // +z
  add_quad(m, c100, c000, c010, c110, cells(s.x), cells(s.y));  // -z
  add_quad(m, c101, c100, c110, c111, cells(s.z), cells(s.y));  // +x
  add_quad(m, c000, c001, c011, c010, cells(s.z), cells(s.y));  // -x
  add_quad(m, c011, c111, c110, c010, cells(s.x), cells(s.z));  // +y
  add_quad(m, c000, c100, c101, c001, cells(s.x), cells(s.z));  // -y
}

void add_cylinder(Mesh& m, V3f base, float radius, float height, int segments,
                  int rings) {
  add_grid(m, segments, rings, [&](float s, float t, V3f& p, V3f& n) {
    const float a = -2.0f * kPi * s;  // clockwise in x-z seen from +y: outward winding
    n = V3f(std::cos(a), 0.0f, std::sin(a));
    p = base + n * radius + V3f(0.0f, height * t, 0.0f);
  });
}

void add_sphere(Mesh& m, V3f centre, float radius, int segments, int rings) {
  add_grid(m, segments, rings, [&](float s, float t, V3f& p, V3f& n) {
    const float phi = -2.0f * kPi * s, theta = kPi * (1.0f - t);
    n = V3f(std::sin(theta) * std::cos(phi), std::cos(theta),
            std::sin(theta) * std::sin(phi));
    p = centre + n * radius;
  });
}

void add_torus(Mesh& m, V3f centre, float major, float minor, int segments, int sides) {
  add_grid(m, segments, sides, [&](float s, float t, V3f& p, V3f& n) {
    const float u = -2.0f * kPi * s, v = 2.0f * kPi * t;
    const V3f radial(std::cos(u), 0.0f, std::sin(u));
    n = radial * std::cos(v) + V3f(0.0f, std::sin(v), 0.0f);
    p = centre + radial * major + n * minor;
  });
}

void add_arch(Mesh& m, float cx, float cy, float r_in, float r_out, float top, float z0,
              float z1, int segments) {
  auto arc = [&](float r, float s) {
    const float a = kPi * s;
    return V3f(cx + r * std::cos(a), cy + r * std::sin(a), 0.0f);
  };
  // Intrados (faces the centre, downward) and the two faces of the band.
  add_grid(m, segments, 1, [&](float s, float t, V3f& p, V3f& n) {
    p = arc(r_in, s);
    n = V3f(cx - p.x, cy - p.y, 0.0f);
    p.z = z0 + (z1 - z0) * t;
  });
  for (const float z : {z0, z1}) {
    const float facing = z == z0 ? -1.0f : 1.0f;
    // Face of the band and its spandrel: from the arc r_in out to the rectangle
    // [cx - r_out, cx + r_out] x [cy, top] that squares the arch off.
    add_grid(m, segments, 1, [&](float s, float t, V3f& p, V3f& n) {
      const V3f inner = arc(r_in, s);
      const float a = kPi * s;
      // The point on the rectangle boundary in the direction of the arc point.
      const float dx = std::cos(a), dy = std::sin(a);
      const float kx = std::abs(dx) > 1e-6f ? r_out / std::abs(dx) : 1e9f;
      const float ky = dy > 1e-6f ? (top - cy) / dy : 1e9f;
      const float k = std::min(kx, ky);
      const V3f outer(cx + dx * k, cy + dy * k, 0.0f);
      p = inner + (outer - inner) * t;
      p.z = z;
      n = V3f(0.0f, 0.0f, facing);
    });
    if (z == z1) {  // the grid winds towards -z; turn the +z face around
      const std::size_t tris = static_cast<std::size_t>(segments) * 2;
      for (std::size_t k = m.indices.size() - tris * 3; k < m.indices.size(); k += 3)
        std::swap(m.indices[k + 1], m.indices[k + 2]);
    }
  }
}

}  // namespace wt
