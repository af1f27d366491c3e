#pragma once
// Direct light from area emitters and point lights with soft shadows. Every shading point
// uses the same fixed samples on each emitter, so the result depends on the point alone:
// the same surface point gets the same value from every view and in every frame.
#include "engine/trace/surface.hpp"

#include <embree3/rtcore.h>

#include <span>
#include <vector>

namespace wt {

class DirectLight {
 public:
  // sample_budget: shadow rays per shading point, shared among emitters by their power.
  DirectLight(const Scene& scene, RTCScene rtc, int sample_budget = 64);

  // Irradiance (W/m^2) at p with unit normal n; with a glossy material, also the
  // radiance of its highlight toward the viewer direction wo (unit, pointing away).
  void evaluate(const V3f& p, const V3f& n, V3f& irradiance,
                const Material* glossy = nullptr, const V3f* wo = nullptr,
                V3f* highlight = nullptr) const;
  V3f irradiance(const V3f& p, const V3f& n) const {
    V3f e;
    evaluate(p, n, e);
    return e;
  }
  // The radiance of a glossy material's highlight toward each of the unit directions wo
  // from the same samples as if none were shadowed (no rays: the segment analysis
  // predicts where a highlight moves), into highlights (as many as wo); one pass over the
  // samples for all directions. Zero for other materials.
  void unshadowed_highlights(const V3f& p, const V3f& n, const Material& glossy,
                             std::span<const V3f> wo, std::span<V3f> highlights) const;
  int sample_count() const;
  // An upper bound of bytes() for `scene`, known before the build.
  static std::size_t bytes_upper_bound(const Scene& scene, int sample_budget);
  std::size_t bytes() const {
    std::size_t b = emitters_.capacity() * sizeof(Emitter);
    for (const Emitter& e : emitters_) b += e.samples.capacity() * sizeof(Sample);
    return b;
  }

 private:
  struct Sample {
    V3f position;
    float area;  // the share of the emitter's area it stands for
  };
  // A triangle, or a quad of two coplanar triangles that share an edge.
  struct Emitter {
    V3f vertex[4];
    int vertex_count = 3;
    V3f centre, normal;  // the normal of the winding's front face
    bool two_sided = false;
    float area = 0, root_area = 0;
    V3f emission;
    std::vector<Sample> samples;
  };

  // A light sample's unoccluded contribution, radiance * (g * scale), before its
  // emitter's scale (the closed form over the samples' weights; 1 for a point light,
  // emitter -1) is known.
  struct PendingLight {
    V3f radiance;
    float g;
    int emitter;
  };
  // The emitters' scales at one shading point, each computed when first asked for.
  struct EmitterScales {
    V3f p, n;
    std::vector<float> weights, scale;
    std::vector<std::uint8_t> known;  // 1: scale computed
    void reset(const V3f& at, const V3f& normal, std::size_t emitters);
    float of(const std::vector<Emitter>& emitters, int emitter);
  };
  template <class Visit>
  void for_each_sample(const V3f& p, const V3f& n, EmitterScales& scales,
                       Visit&& visit) const;

  const Scene& scene_;
  RTCScene rtc_;
  std::vector<Emitter> emitters_;
};

}  // namespace wt
