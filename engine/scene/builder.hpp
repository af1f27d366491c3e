#pragma once
// Tessellated primitives for the scenes made in code. Surfaces are subdivided finely
// enough that the per-vertex indirect light (trace/indirect_light) has vertices to live
// on.
#include "engine/scene/scene.hpp"

#include <string>

namespace wt {

class SceneBuilder {
 public:
  explicit SceneBuilder(std::string name);
  std::uint32_t add_material(Material m);
  // Starts a new object (a new id) and returns it for the shape functions below.
  Mesh& add_object(std::string name, std::uint32_t material);
  Scene finish();  // validates
  Scene& scene() { return scene_; }

 private:
  Scene scene_;
};

// A planar quad p0 p1 p2 p3 (counter-clockwise seen from the side its normal faces),
// cut into nu x nv cells.
void add_quad(Mesh& m, V3f p0, V3f p1, V3f p2, V3f p3, int nu = 1, int nv = 1);
// An axis-aligned box with outward normals; faces cut into cells of about `cell` metres.
void add_box(Mesh& m, V3f lo, V3f hi, float cell = 1e9f);
// A vertical cylinder (axis along +y) without caps, smooth normals.
void add_cylinder(Mesh& m, V3f base, float radius, float height, int segments, int rings);
void add_sphere(Mesh& m, V3f centre, float radius, int segments, int rings);
// A torus around the y axis through `centre`.
void add_torus(Mesh& m, V3f centre, float major, float minor, int segments, int sides);
// A semicircular arch in the x-y plane at depth z in [z0, z1]: the band between radii
// r_in and r_out around (cx, cy), plus the spandrels that square it off up to `top`.
void add_arch(Mesh& m, float cx, float cy, float r_in, float r_out, float top, float z0,
              float z1, int segments);

}  // namespace wt
