#pragma once
// The scene as the engine sees it: triangle meshes ("objects", each with a stable id),
// materials classed by what the method needs to know about them, and lights.
#include "engine/util/vector.hpp"

#include <Imath/ImathBox.h>

#include <cstdint>
#include <string>
#include <vector>

namespace wt {

// Diffuse surfaces are view-independent and can be warped; glossy, mirror and glass are
// view-dependent (candidates for re-tracing); emissive surfaces are area lights.
enum class MaterialClass : std::uint8_t {
  Diffuse = 0,
  Glossy = 1,
  Mirror = 2,
  Glass = 3,
  Emissive = 4
};

const char* to_string(MaterialClass c);
inline bool is_view_dependent(MaterialClass c) {
  return c == MaterialClass::Glossy || c == MaterialClass::Mirror ||
         c == MaterialClass::Glass;
}

// A procedural albedo evaluated at the world-space hit point (view-independent;
// engine/texture evaluates and filters it).
enum class Pattern : std::uint8_t { None = 0, Tiles = 1 };

struct Material {
  std::string name;
  MaterialClass kind = MaterialClass::Diffuse;
  V3f diffuse{0.5f, 0.5f, 0.5f};       // Kd: Lambertian albedo
  V3f specular{0.0f, 0.0f, 0.0f};      // Ks: glossy lobe colour / mirror reflectance
  float exponent = 1.0f;               // Ns: Phong exponent of the glossy lobe
  float ior = 1.5f;                    // Ni: glass index of refraction
  V3f transmission{1.0f, 1.0f, 1.0f};  // Tf: glass filter colour
  V3f emission{0.0f, 0.0f, 0.0f};      // Ke: emitted radiance
  // Emitters emit from the face their winding makes front (counter-clockwise seen from
  // it, as OBJ defines faces); two-sided ones from both (MTL: "two_sided 1"). The back
  // of a one-sided emitter is a diffuse surface of albedo Kd.
  bool two_sided = false;
  Pattern pattern = Pattern::None;
  // MTL map_Kd: an image texture, the index of its file in Scene::texture_files (-1:
  // none). The albedo is Kd times the map's linear colour (the MTL rule), at the texture
  // coordinates of the object's Mesh::texcoords.
  std::int32_t diffuse_map = -1;
  float pattern_period = 0.05f;         // tile size in metres for Pattern::Tiles
  V3f pattern_color{0.1f, 0.1f, 0.1f};  // second colour of the pattern
};

// An albedo that varies over the surface (a pattern or a texture map): filtered over each
// sample's footprint, so the tracer computes footprints for it.
inline bool has_albedo_detail(const Material& m) {
  return m.pattern != Pattern::None || m.diffuse_map >= 0;
}

// One object of the scene. Its id is its index in Scene::objects plus one (0 =
// background).
struct Mesh {
  std::string name;
  std::uint32_t material = 0;
  std::vector<V3f> positions;
  std::vector<V3f> normals;            // one per position, unit length (shading normals)
  std::vector<std::uint32_t> indices;  // three per triangle
  // OBJ texture coordinates (v up), one per position; empty unless the material has a
  // texture map.
  std::vector<V2f> texcoords;
  std::size_t triangle_count() const { return indices.size() / 3; }
};

struct PointLight {
  V3f position;
  V3f intensity;  // W/sr per channel: irradiance at distance d is intensity * cos / d^2
};

struct Scene {
  std::string name;
  // The bytes the meshes and materials hold.
  std::size_t bytes() const;
  std::vector<Material> materials;
  std::vector<Mesh> objects;
  std::vector<PointLight> point_lights;
  // The image files of the materials' texture maps (paths as found beside the MTL).
  std::vector<std::string> texture_files;

  std::size_t triangle_count() const;
  Imath::Box3f bounds() const;
  bool has_view_dependent_materials() const;
  // Mirror or glass objects: rays that go on past their hits (secondary rays).
  bool has_mirrors_or_glass() const;
  bool has_emitters() const;
  // Throws wt::Error when the scene cannot be rendered (no triangles, a NaN vertex,
  // indices out of range, a material index out of range), naming the object.
  void validate() const;
};

// Appends two emissive ceiling panels (one object, the last id) when the scene has no
// emitters and no point lights (the conference room ships none). The world is y-up.
void add_default_lights(Scene& scene);

}  // namespace wt
