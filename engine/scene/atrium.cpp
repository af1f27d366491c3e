#include "engine/scene/builder.hpp"
#include "engine/scene/builtin_scenes.hpp"

namespace wt {

namespace {
// Dimensions in metres. The hall spans x in [-kHalfX, kHalfX], z in [-kHalfZ, kHalfZ].
constexpr float kHalfX = 12.0f, kHalfZ = 8.0f, kHeight = 12.0f, kStorey = 4.0f;
constexpr float kColumnZ = 4.5f, kColumnRadius = 0.35f, kColumnSpacing = 3.0f;
constexpr int kColumnsPerRow = 8;

Material diffuse(const char* name, V3f albedo) {
  Material m;
  m.name = name;
  m.diffuse = albedo;
  return m;
}
}  // namespace

Scene make_atrium() {
  SceneBuilder b("atrium");
  Material floor_mat = diffuse("floor tiles", V3f(0.78f, 0.76f, 0.72f));
  floor_mat.pattern = Pattern::Tiles;
  floor_mat.pattern_period = 0.06f;  // 3 cm squares: far below a pixel a few metres away
  floor_mat.pattern_color = V3f(0.10f, 0.09f, 0.09f);
  const auto floor_m = b.add_material(floor_mat);
  const auto wall_m = b.add_material(diffuse("plaster", V3f(0.72f, 0.66f, 0.58f)));
  const auto ceiling_m = b.add_material(diffuse("ceiling", V3f(0.6f, 0.6f, 0.62f)));
  const auto stone_m = b.add_material(diffuse("stone", V3f(0.55f, 0.52f, 0.48f)));
  const auto slab_m = b.add_material(diffuse("gallery slab", V3f(0.62f, 0.6f, 0.56f)));
  const auto rail_m = b.add_material(diffuse("balustrade", V3f(0.25f, 0.18f, 0.12f)));
  Material mirror;
  mirror.name = "mirror";
  mirror.kind = MaterialClass::Mirror;
  mirror.diffuse = V3f(0.02f, 0.02f, 0.02f);
  mirror.specular = V3f(0.92f, 0.92f, 0.92f);
  const auto mirror_m = b.add_material(mirror);
  Material glass;
  glass.name = "glass";
  glass.kind = MaterialClass::Glass;
  glass.diffuse = V3f(0, 0, 0);
  glass.ior = 1.5f;
  glass.transmission = V3f(0.92f, 0.96f, 0.94f);
  const auto glass_m = b.add_material(glass);
  Material glossy;
  glossy.name = "lacquer";
  glossy.kind = MaterialClass::Glossy;
  glossy.diffuse = V3f(0.45f, 0.05f, 0.04f);
  glossy.specular = V3f(0.5f, 0.5f, 0.5f);
  glossy.exponent = 120.0f;
  const auto glossy_m = b.add_material(glossy);
  Material sky;
  sky.name = "skylight";
  sky.kind = MaterialClass::Emissive;
  sky.diffuse = V3f(0, 0, 0);
  sky.emission = V3f(9.0f, 9.0f, 8.5f);
  const auto sky_m = b.add_material(sky);
  Material lamp = sky;
  lamp.name = "aisle lamp";
  lamp.emission = V3f(6.0f, 5.0f, 3.8f);
  const auto lamp_m = b.add_material(lamp);

  // Floor, walls, ceiling: cells of 0.5 m so the indirect light has vertices to live on.
  add_quad(b.add_object("floor", floor_m), V3f(-kHalfX, 0, kHalfZ),
           V3f(kHalfX, 0, kHalfZ), V3f(kHalfX, 0, -kHalfZ), V3f(-kHalfX, 0, -kHalfZ), 48,
           32);
  add_quad(b.add_object("ceiling", ceiling_m), V3f(-kHalfX, kHeight, -kHalfZ),
           V3f(kHalfX, kHeight, -kHalfZ), V3f(kHalfX, kHeight, kHalfZ),
           V3f(-kHalfX, kHeight, kHalfZ), 24, 16);
  Mesh& walls = b.add_object("walls", wall_m);
  add_quad(walls, V3f(-kHalfX, 0, -kHalfZ), V3f(kHalfX, 0, -kHalfZ),
           V3f(kHalfX, kHeight, -kHalfZ), V3f(-kHalfX, kHeight, -kHalfZ), 24, 12);
  add_quad(walls, V3f(kHalfX, 0, kHalfZ), V3f(-kHalfX, 0, kHalfZ),
           V3f(-kHalfX, kHeight, kHalfZ), V3f(kHalfX, kHeight, kHalfZ), 24, 12);
  add_quad(walls, V3f(-kHalfX, 0, kHalfZ), V3f(-kHalfX, 0, -kHalfZ),
           V3f(-kHalfX, kHeight, -kHalfZ), V3f(-kHalfX, kHeight, kHalfZ), 16, 12);
  add_quad(walls, V3f(kHalfX, 0, -kHalfZ), V3f(kHalfX, 0, kHalfZ),
           V3f(kHalfX, kHeight, kHalfZ), V3f(kHalfX, kHeight, -kHalfZ), 16, 12);

  // Two rows of columns through all storeys, arches between them on the two lower
  // storeys, galleries with balustrades behind the columns.
  for (int side = -1; side <= 1; side += 2) {
    const float z = static_cast<float>(side) * kColumnZ;
    for (int i = 0; i < kColumnsPerRow; ++i) {
      const float x =
          (static_cast<float>(i) - 0.5f * (kColumnsPerRow - 1)) * kColumnSpacing;
      Mesh& column = b.add_object("column", stone_m);
      add_cylinder(column, V3f(x, 0, z), kColumnRadius, kHeight, 48, 24);
      add_box(column, V3f(x - 0.5f, 0, z - 0.5f),
              V3f(x + 0.5f, 0.3f, z + 0.5f));  // plinth
    }
    for (int storey = 0; storey < 2; ++storey) {
      const float slab = kStorey * static_cast<float>(storey + 1);
      Mesh& arches = b.add_object("arches", stone_m);
      for (int i = 0; i + 1 < kColumnsPerRow; ++i) {
        const float x =
            (static_cast<float>(i) + 0.5f - 0.5f * (kColumnsPerRow - 1)) * kColumnSpacing;
        const float span = 0.5f * kColumnSpacing - kColumnRadius;
        add_arch(arches, x, slab - span - 0.25f, span, 0.5f * kColumnSpacing, slab,
                 z - 0.2f, z + 0.2f, 32);
      }
      const float z_in = z + static_cast<float>(side) * 0.2f,
                  z_out = static_cast<float>(side) * kHalfZ;
      add_box(b.add_object("gallery", slab_m), V3f(-kHalfX, slab, std::min(z_in, z_out)),
              V3f(kHalfX, slab + 0.3f, std::max(z_in, z_out)), 0.5f);
      Mesh& rail = b.add_object("balustrade", rail_m);
      const float zr = z + static_cast<float>(side) * 0.35f;
      add_box(rail, V3f(-kHalfX, slab + 1.0f, zr - 0.06f),
              V3f(kHalfX, slab + 1.1f, zr + 0.06f), 0.5f);
      for (float x = -kHalfX + 0.25f; x < kHalfX; x += 0.5f)
        add_box(rail, V3f(x - 0.04f, slab + 0.3f, zr - 0.04f),
                V3f(x + 0.04f, slab + 1.0f, zr + 0.04f));
    }
    // Lamps under the first gallery light the aisles.
    for (float x : {-9.0f, -3.0f, 3.0f, 9.0f}) {
      const float zc = static_cast<float>(side) * 6.25f, y = kStorey - 0.02f;
      add_quad(b.add_object("aisle lamp", lamp_m), V3f(x - 0.5f, y, zc - 0.5f),
               V3f(x + 0.5f, y, zc - 0.5f), V3f(x + 0.5f, y, zc + 0.5f),
               V3f(x - 0.5f, y, zc + 0.5f));
    }
  }

  // Skylights in the ceiling over the nave.
  for (float x : {-8.0f, 0.0f, 8.0f}) {
    const float y = kHeight - 0.02f;
    add_quad(b.add_object("skylight", sky_m), V3f(x - 2.0f, y, -1.5f),
             V3f(x + 2.0f, y, -1.5f), V3f(x + 2.0f, y, 1.5f), V3f(x - 2.0f, y, 1.5f));
  }

  // The view-dependent pieces: a mirror on the west wall, a glass sphere and a glossy
  // torus on pedestals in the nave.
  Mesh& frame = b.add_object("mirror frame", rail_m);
  add_box(frame, V3f(-kHalfX, 0.35f, -2.2f), V3f(-kHalfX + 0.08f, 3.7f, 2.2f));
  add_quad(b.add_object("mirror", mirror_m), V3f(-kHalfX + 0.1f, 0.5f, 2.0f),
           V3f(-kHalfX + 0.1f, 0.5f, -2.0f), V3f(-kHalfX + 0.1f, 3.5f, -2.0f),
           V3f(-kHalfX + 0.1f, 3.5f, 2.0f));
  add_box(b.add_object("pedestal", stone_m), V3f(2.4f, 0, -0.6f), V3f(3.6f, 0.4f, 0.6f),
          0.3f);
  add_sphere(b.add_object("glass sphere", glass_m), V3f(3.0f, 1.3f, 0.0f), 0.9f, 96, 48);
  add_box(b.add_object("pedestal", stone_m), V3f(-4.6f, 0, -0.6f), V3f(-3.4f, 0.7f, 0.6f),
          0.3f);
  add_torus(b.add_object("glossy torus", glossy_m), V3f(-4.0f, 1.45f, 0.0f), 0.55f, 0.22f,
            96, 32);
  return b.finish();
}

CameraPath atrium_path() {
  const Imath::V3d up(0, 1, 0);
  std::vector<PathKey> keys = {
      {0, {9.5, 1.7, -1.6}, {0.0, 1.5, 0.2}, up, 60},
      {50, {5.6, 1.7, -2.2}, {-2.0, 1.4, 1.4}, up, 60},
      {100, {1.2, 1.7, -2.1}, {-5.5, 1.9, -4.6}, up, 60},
      {150, {-3.0, 1.7, -1.3}, {-12.0, 1.9, 0.4}, up, 60},
      {199, {-6.8, 1.7, 0.9}, {-12.0, 2.6, 3.6}, up, 60},
  };
  return CameraPath(std::move(keys), 30.0, "built-in atrium path");
}

}  // namespace wt
