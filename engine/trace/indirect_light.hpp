#pragma once
// View-independent indirect diffuse light, computed once per scene: irradiance at a set
// of surface points from every bounce of the direct light, interpolated over triangles at
// shading time. The first bounce is a final gather over a fixed set of cosine-distributed
// directions; the later ones iterate the gather over the first one's hits until a bounce
// adds less than 0.1 % (radiosity-style gathering between the points). It is a function
// of the surface point alone, so warped pixels stay right.
//
// The points are the mesh's vertices, and on triangles larger than a cell (files with
// walls of two triangles, like the Cornell box) a lattice of points inside the triangle,
// so that large surfaces still get a smoothly varying indirect light. The geometry that
// is traced is left as it is (no T-junction cracks).
#include "engine/texture/texture_maps.hpp"
#include "engine/trace/direct_light.hpp"
#include "engine/trace/surface.hpp"

#include <embree3/rtcore.h>

#include <vector>

namespace wt {

class IndirectLight {
 public:
  // rays_per_point = 0 turns indirect light off; fewer are used when the scene has many
  // points (a fixed budget of gather rays).
  // maps: the scene's texture maps (null: none), whose mean colours the bounces see.
  IndirectLight(const Scene& scene, RTCScene rtc, int rays_per_point, int threads,
                const TextureMaps* maps = nullptr);
  // What the gather computes for a scene, all that a light cache keeps: the values of
  // every object's points (the layout follows from the geometry) and the gather's
  // figures.
  struct Values {
    std::vector<std::vector<V3f>> values;  // [object][2 * point + side]
    int rays_per_point = 0, bounces = 0;
    double last_change = 0.0;
  };
  // The store of values computed before for this scene (engine/trace/light_cache.hpp),
  // bit for bit what the gather gave. Throws wt::Error when they do not fit its layout
  // (another object count, another number of points on an object) or are not finite.
  IndirectLight(const Scene& scene, Values stored);
  Values values() const { return {values_, rays_per_point_, bounces_, last_change_}; }
  V3f irradiance(const SurfacePoint& s) const;
  std::size_t point_count() const { return points_; }
  int rays_per_point() const { return rays_per_point_; }
  // Bounces of diffuse light gathered (1 = the first one only), and the share of the
  // indirect light that the last one changed.
  int bounces() const { return bounces_; }
  double last_change() const { return last_change_; }
  // What building the store for `scene` holds at its peak (the values, the lattices and
  // the gather's work list), from the geometry alone: known before the build.
  static std::size_t setup_bytes(const Scene& scene, int rays_per_point);
  // What the built store keeps (the values and lattices), from the geometry alone.
  static std::size_t stored_bytes(const Scene& scene);
  // The bytes of the stored values and lattices.
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const Store& s : stores_)
      b += (s.cells.capacity() + s.offset.capacity()) * sizeof(std::uint32_t);
    for (const auto& v : values_) b += v.capacity() * sizeof(V3f);
    return b;
  }

  // Where the values of one object live. Each point holds two values: [2 k] on the side
  // its vertex normals point to, [2 k + 1] on the other (a wall of a room is lit on the
  // inside, and normals made from a file's winding do not say which side is in).
  struct Store {
    std::vector<std::uint32_t>
        cells;  // per triangle: lattice cells per edge (1 = vertices only)
    std::vector<std::uint32_t>
        offset;  // per triangle: first lattice point (when cells > 1)
    std::size_t lattice_points =
        0;  // points [vertex count, vertex count + lattice_points)
  };

 private:
  const Scene& scene_;
  std::vector<Store> stores_;
  std::vector<std::vector<V3f>> values_;  // [object][2 * point + side]
  std::size_t points_ = 0;
  int rays_per_point_ = 0;
  int bounces_ = 0;
  double last_change_ = 0.0;
};

}  // namespace wt
