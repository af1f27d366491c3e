#include "engine/scene/scene.hpp"

#include "engine/scene/error.hpp"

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

bool Scene::has_emitters() const {
  for (const Mesh& m : objects)
    if (materials[m.material].kind == MaterialClass::Emissive) return true;
  return false;
}

static bool finite(const V3f& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void Scene::validate() const {
  const std::string where = "scene '" + name + "'";
  if (triangle_count() == 0) throw Error(where + ": no triangles (empty scene)");
  for (const Mesh& m : objects) {
    const std::string obj = where + ", object '" + m.name + "'";
    if (m.material >= materials.size()) throw Error(obj + ": material index out of range");
    if (m.normals.size() != m.positions.size()) throw Error(obj + ": normals and positions differ in count");
    if (m.indices.size() % 3 != 0) throw Error(obj + ": index count is not a multiple of 3");
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      if (!finite(m.positions[i])) throw Error(obj + ": vertex " + std::to_string(i) + " is not finite");
      if (!finite(m.normals[i])) throw Error(obj + ": normal " + std::to_string(i) + " is not finite");
    }
    for (std::uint32_t idx : m.indices)
      if (idx >= m.positions.size()) throw Error(obj + ": vertex index " + std::to_string(idx) + " out of range");
  }
  for (const PointLight& l : point_lights)
    if (!finite(l.position) || !finite(l.intensity)) throw Error(where + ": point light is not finite");
}

void add_default_lights(Scene& scene, V3f up) {
  if (scene.has_emitters() || !scene.point_lights.empty()) return;
  const Imath::Box3f b = scene.bounds();
  const V3f size = b.size();
  const V3f c = b.center();
  // Two point lights at 90 % of the height, over the quarter points of the longer
  // horizontal axis: soft enough for an interior, and the same from every view.
  const bool z_up = std::abs(up.z) > std::abs(up.y);
  const float h = z_up ? b.min.z + 0.9f * size.z : b.min.y + 0.9f * size.y;
  const float extent = z_up ? std::max(size.x, size.y) : std::max(size.x, size.z);
  const float power = 2.0f * extent * extent;  // ~ irradiance of a few W/m^2 at the floor
  for (float s : {-0.25f, 0.25f}) {
    V3f p = c;
    if (z_up) {
      p.z = h;
      (size.x >= size.y ? p.x : p.y) += s * (size.x >= size.y ? size.x : size.y);
    } else {
      p.y = h;
      (size.x >= size.z ? p.x : p.z) += s * (size.x >= size.z ? size.x : size.z);
    }
    scene.point_lights.push_back({p, V3f(power, power, power)});
  }
}

}  // namespace wt
