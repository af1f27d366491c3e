#include "engine/scene/scene.hpp"

#include "engine/util/error.hpp"

#include <cmath>

namespace wt {

const char* to_string(MaterialClass c) {
  switch (c) {
    case MaterialClass::Diffuse: return "diffuse";
    case MaterialClass::Glossy: return "glossy";
    case MaterialClass::Mirror: return "mirror";
    case MaterialClass::Glass: return "glass";
    case MaterialClass::Emissive: return "emissive";
  }
  return "unknown";
}

std::size_t Scene::triangle_count() const {
  std::size_t n = 0;
  for (const Mesh& m : objects) n += m.triangle_count();
  return n;
}

std::size_t Scene::bytes() const {
  std::size_t b = materials.capacity() * sizeof(Material) +
                  objects.capacity() * sizeof(Mesh) +
                  point_lights.capacity() * sizeof(PointLight);
  for (const Mesh& m : objects)
    b += (m.positions.capacity() + m.normals.capacity()) * sizeof(V3f) +
         m.indices.capacity() * sizeof(std::uint32_t) +
         m.texcoords.capacity() * sizeof(V2f);
  for (const std::string& f : texture_files) b += f.capacity();
  return b;
}

Imath::Box3f Scene::bounds() const {
  Imath::Box3f box;
  for (const Mesh& m : objects)
    for (const V3f& p : m.positions) box.extendBy(p);
  return box;
}

bool Scene::has_view_dependent_materials() const {
  for (const Mesh& m : objects)
    if (is_view_dependent(materials[m.material].kind)) return true;
  return false;
}

bool Scene::has_mirrors_or_glass() const {
  for (const Mesh& m : objects)
    if (materials[m.material].kind == MaterialClass::Mirror ||
        materials[m.material].kind == MaterialClass::Glass)
      return true;
  return false;
}

bool Scene::has_emitters() const {
  for (const Mesh& m : objects)
    if (materials[m.material].kind == MaterialClass::Emissive) return true;
  return false;
}

static bool finite(const V3f& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void Scene::validate() const {
  const std::string where = "scene '" + name + "'";
  if (triangle_count() == 0) throw Error(where + ": no triangles (empty scene)");
  for (const Mesh& m : objects) {
    const std::string obj = where + ", object '" + m.name + "'";
    if (m.material >= materials.size())
      throw Error(obj + ": material index out of range");
    if (m.normals.size() != m.positions.size())
      throw Error(obj + ": normals and positions differ in count");
    if (m.indices.size() % 3 != 0)
      throw Error(obj + ": index count is not a multiple of 3");
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      if (!finite(m.positions[i]))
        throw Error(obj + ": vertex " + std::to_string(i) + " is not finite");
      if (!finite(m.normals[i]))
        throw Error(obj + ": normal " + std::to_string(i) + " is not finite");
    }
    if (!m.texcoords.empty() && m.texcoords.size() != m.positions.size())
      throw Error(obj + ": texture coordinates and positions differ in count");
    for (std::size_t i = 0; i < m.texcoords.size(); ++i)
      if (!std::isfinite(m.texcoords[i].x) || !std::isfinite(m.texcoords[i].y))
        throw Error(obj + ": texture coordinate " + std::to_string(i) + " is not finite");
    const std::int32_t map = materials[m.material].diffuse_map;
    if (map >= 0 && static_cast<std::size_t>(map) >= texture_files.size())
      throw Error(obj + ": texture map index out of range");
    for (std::uint32_t idx : m.indices)
      if (idx >= m.positions.size())
        throw Error(obj + ": vertex index " + std::to_string(idx) + " out of range");
  }
  for (const PointLight& l : point_lights)
    if (!finite(l.position) || !finite(l.intensity))
      throw Error(where + ": point light is not finite");
}

void add_default_lights(Scene& scene) {
  if (scene.has_emitters() || !scene.point_lights.empty()) return;
  const Imath::Box3f b = scene.bounds();
  const V3f size = b.size();
  // Two ceiling panels over the quarter points of the longer horizontal axis, facing
  // down, bright enough for about 4 W/m^2 on the floor: an interior lit from above.
  const bool along_x = size.x >= size.z;
  const float long_side = along_x ? size.x : size.z,
              short_side = along_x ? size.z : size.x;
  const float half_long = 0.08f * long_side, half_short = 0.12f * short_side;
  const float y = b.min.y + 0.98f * size.y;
  const float height = std::max(0.98f * size.y, 1e-3f * long_side);
  const float area = 4.0f * half_long * half_short;
  const float radiance = area > 0 ? 4.0f * height * height / (2.0f * area) : 1.0f;
  Material light;
  light.name = "default ceiling light";
  light.kind = MaterialClass::Emissive;
  light.diffuse = V3f(0.8f, 0.8f, 0.8f);
  light.emission = V3f(radiance, radiance, radiance);
  scene.materials.push_back(light);
  Mesh m;
  m.name = "default ceiling lights";
  m.material = static_cast<std::uint32_t>(scene.materials.size() - 1);
  const V3f c = b.center();
  for (const float s : {-0.25f, 0.25f}) {
    const V3f centre =
        along_x ? V3f(c.x + s * size.x, y, c.z) : V3f(c.x, y, c.z + s * size.z);
    const V3f du = along_x ? V3f(half_long, 0, 0) : V3f(0, 0, half_long);
    const V3f dv = along_x ? V3f(0, 0, half_short) : V3f(half_short, 0, 0);
    const auto first = static_cast<std::uint32_t>(m.positions.size());
    for (const V3f& corner :
         {centre - du - dv, centre + du - dv, centre + du + dv, centre - du + dv}) {
      m.positions.push_back(corner);
      m.normals.push_back(V3f(0, -1, 0));
    }
    // Emitters light their front only: wound so that the front faces down.
    const V3f front = (m.positions[first + 1] - m.positions[first])
                          .cross(m.positions[first + 2] - m.positions[first]);
    if (front.y <= 0.0f)
      m.indices.insert(m.indices.end(),
                       {first, first + 1, first + 2, first, first + 2, first + 3});
    else
      m.indices.insert(m.indices.end(),
                       {first, first + 2, first + 1, first, first + 3, first + 2});
  }
  scene.objects.push_back(std::move(m));
}

}  // namespace wt
