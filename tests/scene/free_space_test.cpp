// The default path of a scene without one stays in free space: its eyes keep half a grid
// cell (and a near plane) from every triangle, measured against the triangles themselves
// (closest points computed here, not by the grid); a room closed above is walked inside,
// an object is orbited from outside, and a scene the built-in walk already suits keeps it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/scene/free_space.hpp"

namespace wt {
namespace {

using Imath::V3d;

// Distance from p to triangle abc (closest point by regions: Ericson, Real-Time
// Collision Detection, 5.1.5).
double distance_to_triangle(const V3d& p, const V3d& a, const V3d& b, const V3d& c) {
  const V3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).length();
  const V3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).length();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).length();
  const V3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).length();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).length();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).length();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).length();
}

double distance_to_scene(const V3d& p, const Scene& s) {
  double best = 1e30;
  for (const Mesh& m : s.objects)
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const auto v = [&](std::size_t i) {
        const V3f& q = m.positions[m.indices[t + i]];
        return V3d(q.x, q.y, q.z);
      };
      best = std::min(best, distance_to_triangle(p, v(0), v(1), v(2)));
    }
  return best;
}

// An axis-aligned box as 12 triangles.
void add_box(Scene& s, V3f lo, V3f hi, const char* name) {
  Mesh m;
  m.name = name;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back(V3f(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z));
  const std::uint32_t q[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                 {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : q) m.indices.insert(m.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
  s.objects.push_back(std::move(m));
}

Scene room() {
  Scene s;
  s.materials.emplace_back();
  add_box(s, V3f(0, 0, 0), V3f(6, 3, 6), "room");  // floor, ceiling and four walls
  return s;
}

void expect_clear(const DefaultPath& d, const Scene& s, double clearance) {
  for (int f = 0; f < d.path.frame_count(); ++f) {
    const V3d eye = d.path.pose(f).eye;
    EXPECT_GE(distance_to_scene(eye, s), clearance) << d.kind << " frame " << f;
  }
}

TEST(FreeSpacePath, ARoomTheBuiltInWalkSuitsKeepsIt) {
  const Scene s = room();
  const DefaultPath d = free_space_path(s);
  EXPECT_STREQ(d.kind, "walk");
  const CameraPath built_in = default_path(s.bounds(), V3d(0, 1, 0));
  ASSERT_EQ(d.path.keys().size(), built_in.keys().size());
  for (std::size_t k = 0; k < built_in.keys().size(); ++k)
    EXPECT_EQ(d.path.keys()[k].eye, built_in.keys()[k].eye);
  expect_clear(d, s, 0.5 * 6.0 / 64);
}

TEST(FreeSpacePath, APillarOnTheBuiltInWalkIsWalkedAround) {
  Scene s = room();
  // A 20 cm wall along the room's centre line, where the built-in walk runs (x = 3,
  // z from 5.4 to 3.9 m: inside it), and a 4 cm wall across the room at z = 3.5.
  add_box(s, V3f(2.9f, 0, 0), V3f(3.1f, 3, 6), "spine");
  add_box(s, V3f(1, 0, 3.48f), V3f(6, 3, 3.52f), "wall");
  const Imath::Box3f spine(V3f(2.9f, 0, 0), V3f(3.1f, 3, 6));
  const CameraPose built_in = default_path(s.bounds(), V3d(0, 1, 0)).pose(0);
  ASSERT_TRUE(spine.intersects(V3f(static_cast<float>(built_in.eye.x),
                                   static_cast<float>(built_in.eye.y),
                                   static_cast<float>(built_in.eye.z))))
      << "the built-in walk starts inside the spine";
  const DefaultPath d = free_space_path(s);
  EXPECT_STREQ(d.kind, "free walk");
  expect_clear(d, s, 0.5 * 6.0 / 64);
  // It walks: the eye moves at least a metre.
  EXPECT_GT((d.path.pose(d.path.frame_count() - 1).eye - d.path.pose(0).eye).length(), 1.0);
}

TEST(FreeSpacePath, AnObjectIsOrbitedFromOutsideLookingAtIt) {
  // A car: a hollow body 4 x 0.5 x 2 m and a cabin on its middle. The built-in walk
  // would run inside the cabin (as it ran inside the downloaded car's body, all black).
  Scene s;
  s.materials.emplace_back();
  add_box(s, V3f(0, 0, 0), V3f(2, 0.5f, 4), "body");
  add_box(s, V3f(0.2f, 0.5f, 1), V3f(1.8f, 1.3f, 3), "cabin");
  const DefaultPath d = free_space_path(s);
  EXPECT_STREQ(d.kind, "orbit");
  const Imath::Box3f b = s.bounds();
  const V3d centre(b.center().x, b.center().y, b.center().z);
  for (int f = 0; f < d.path.frame_count(); ++f) {
    const CameraPose p = d.path.pose(f);
    EXPECT_FALSE(b.intersects(V3f(static_cast<float>(p.eye.x), static_cast<float>(p.eye.y),
                                  static_cast<float>(p.eye.z))))
        << "frame " << f;
    EXPECT_LT((p.target - centre).length(), 1e-6) << "frame " << f;
  }
  expect_clear(d, s, 1.0);
  // Once round: the first and last eyes meet, the middle one is opposite.
  const V3d first = d.path.pose(0).eye, last = d.path.pose(d.path.frame_count() - 1).eye;
  EXPECT_LT((first - last).length(), 1e-6);
  const V3d mid = d.path.pose(0.5 * (d.path.frame_count() - 1)).eye;
  EXPECT_LT((mid - centre).dot(first - centre), 0);
}

TEST(OccupancyGrid, MarksTheCellsATriangleCrossesAndNoOthers) {
  Scene s;
  s.materials.emplace_back();
  Mesh m;
  // A big slanted triangle and a far corner point that sets the bounds to 0..8.
  m.positions = {{0, 0, 0}, {8, 0, 0}, {0, 8, 8}, {8, 8, 8}};
  m.indices = {0, 1, 2};
  s.objects.push_back(m);
  const OccupancyGrid g(s, 16);  // half-metre cells
  EXPECT_DOUBLE_EQ(g.cell_size(), 0.5);
  int marked = 0, wrong = 0;
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        if (!g.occupied(Imath::V3i(x, y, z))) continue;
        ++marked;
        const V3d centre((x + 0.5) * 0.5, (y + 0.5) * 0.5, (z + 0.5) * 0.5);
        // A marked cell lies on the triangle (its centre within the cell's half diagonal).
        if (distance_to_triangle(centre, {0, 0, 0}, {8, 0, 0}, {0, 8, 8}) >
            0.5 * 0.5 * std::sqrt(3.0) + 1e-9)
          ++wrong;
      }
  EXPECT_GT(marked, 100);
  EXPECT_EQ(wrong, 0);
  // Cells on the triangle's plane are marked: the midpoint of the hypotenuse's side.
  EXPECT_TRUE(g.occupied(g.cell(V3d(4, 2, 2))));
  EXPECT_FALSE(g.free_at(V3d(4, 2, 2.6), 1));
  EXPECT_TRUE(g.free_at(V3d(7, 7, 1), 1));
}

}  // namespace
}  // namespace wt
