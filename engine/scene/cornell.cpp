#include "engine/scene/builder.hpp"
#include "engine/scene/builtin_scenes.hpp"

#include <array>

namespace wt {

namespace {
using Quad = std::array<V3f, 4>;
// Cornell's measured corner coordinates, in millimetres.
V3f mm(float x, float y, float z) { return V3f(x, y, z) * 0.001f; }

void add_measured_quad(Mesh& m, const Quad& q, int cells) {
  add_quad(m, q[0], q[1], q[2], q[3], cells, cells);
}

void add_block(Mesh& m, const Quad& top, float height, int cells) {
  add_measured_quad(m, top, cells);
  for (int i = 0; i < 4; ++i) {
    const V3f a = top[static_cast<std::size_t>(i)],
              c = top[static_cast<std::size_t>((i + 1) % 4)];
    add_quad(m, V3f(a.x, a.y - height, a.z), V3f(c.x, c.y - height, c.z), c, a, cells,
             cells);
  }
}

Material diffuse(const char* name, V3f albedo) {
  Material m;
  m.name = name;
  m.diffuse = albedo;
  return m;
}
}  // namespace

Scene make_cornell_box() {
  SceneBuilder b("cornell");
  const auto white = b.add_material(diffuse("white", V3f(0.73f, 0.73f, 0.73f)));
  const auto red = b.add_material(diffuse("red", V3f(0.63f, 0.065f, 0.05f)));
  const auto green = b.add_material(diffuse("green", V3f(0.14f, 0.45f, 0.091f)));
  Material light;
  light.name = "light";
  light.kind = MaterialClass::Emissive;
  light.diffuse = V3f(0.78f, 0.78f, 0.78f);
  light.emission = V3f(17.0f, 12.0f, 4.0f);
  const auto light_m = b.add_material(light);

  constexpr int kCells = 8;
  add_measured_quad(
      b.add_object("floor", white),
      {mm(552.8f, 0, 0), mm(0, 0, 0), mm(0, 0, 559.2f), mm(549.6f, 0, 559.2f)}, kCells);
  add_measured_quad(b.add_object("ceiling", white),
                    {mm(556, 548.8f, 0), mm(556, 548.8f, 559.2f), mm(0, 548.8f, 559.2f),
                     mm(0, 548.8f, 0)},
                    kCells);
  add_measured_quad(b.add_object("back wall", white),
                    {mm(549.6f, 0, 559.2f), mm(0, 0, 559.2f), mm(0, 548.8f, 559.2f),
                     mm(556, 548.8f, 559.2f)},
                    kCells);
  add_measured_quad(
      b.add_object("right wall", green),
      {mm(0, 0, 559.2f), mm(0, 0, 0), mm(0, 548.8f, 0), mm(0, 548.8f, 559.2f)}, kCells);
  add_measured_quad(b.add_object("left wall", red),
                    {mm(552.8f, 0, 0), mm(549.6f, 0, 559.2f), mm(556, 548.8f, 559.2f),
                     mm(556, 548.8f, 0)},
                    kCells);
  add_measured_quad(b.add_object("light", light_m),
                    {mm(343, 548.7f, 227), mm(343, 548.7f, 332), mm(213, 548.7f, 332),
                     mm(213, 548.7f, 227)},
                    1);
  add_block(b.add_object("short block", white),
            {mm(130, 165, 65), mm(82, 165, 225), mm(240, 165, 272), mm(290, 165, 114)},
            0.165f, 4);
  add_block(b.add_object("tall block", white),
            {mm(423, 330, 247), mm(265, 330, 296), mm(314, 330, 456), mm(472, 330, 406)},
            0.330f, 4);
  return b.finish();
}

CameraPath cornell_path() {
  // The published camera: at (278, 273, -800) mm looking down +z, 35 mm lens on a 25 mm
  // film, i.e. a vertical field of view of 2 atan(12.5 / 35) = 39.3 degrees.
  const Imath::V3d up(0, 1, 0);
  std::vector<PathKey> keys = {
      {0, {0.278, 0.273, -0.800}, {0.278, 0.273, 0.0}, up, 39.3},
      {30, {0.238, 0.283, -0.650}, {0.268, 0.263, 0.0}, up, 39.3},
      {59, {0.318, 0.273, -0.520}, {0.288, 0.253, 0.0}, up, 39.3},
  };
  return CameraPath(std::move(keys), 30.0, "built-in cornell path");
}

}  // namespace wt
