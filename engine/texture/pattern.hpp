#pragma once
// Procedural patterns (Material::pattern): a view-independent albedo evaluated at a world
// point, box-filtered in closed form over a sample's footprint so that it does not alias
// at one sample per pixel.
#include "engine/scene/scene.hpp"
#include "engine/texture/footprint.hpp"

namespace wt {

// Albedo at a world point, with the material's procedural pattern box-filtered over the
// footprint (none: the pattern's value at p).
V3f albedo_at(const Material& m, const V3f& p, const Footprint& footprint = {});

// A material's pattern box-filtered over one footprint, prepared once for every sample
// that shares the footprint (a pixel's sub-samples, engine/texture/retexture.cpp):
// albedo(p) is albedo_at(m, p, footprint), bit for bit, without recomputing the
// footprint's widths, fades and reciprocals, and with the taps' box means computed per
// axis over all taps at once. Holds a reference to `m`.
class PatternFilter {
 public:
  PatternFilter(const Material& m, const Footprint& footprint);
  V3f albedo(const V3f& p) const;
  // albedo(p[k]) into out[k] for count <= kMaxPoints points: the taps of every point
  // that needs them go through each axis' box means at once (a pixel's sub-samples share
  // one filter; a few points' taps fill the vector lanes that one point's four leave
  // idle). Each point's albedo is the same, bit for bit, whatever the batch.
  static constexpr int kMaxPoints = 16;
  void albedos(const V3f* p, int count, V3f* out) const;

 private:
  static constexpr int kMaxTaps = 8;
  // The box means of `count` tap centres q along `axis` into out.
  void box_means(const double* __restrict q, int count, int axis,
                 double* __restrict out) const;
  const Material& material_;
  bool tiles_ = false, flat_y_ = false;
  int taps_ = 1;
  double h_ = 0, inv_h_ = 0, inv_period_ = 0, fade_ = 0;
  double reach_[3] = {}, dx_[3] = {}, dy_[3] = {};
  double box_[3] = {}, inv_box_[3] = {}, half_box_[3] = {};
  bool point_[3] = {};
  double offsets_[kMaxTaps] = {};
};

// Where a surface point reads its pattern: a hair (a thousandth of the period) inside the
// surface, behind `facing_normal` (toward the ray's side). A 3D pattern has cell walls on
// planes such as the floor's; there the point's rounding would pick either cell, and a
// point recomputed from a depth (the warp's) must pick the cell the tracer picked.
V3f pattern_point(const Material& m, const V3f& p, const V3f& facing_normal);
// The pattern's mean: what the indirect light sees (it needs no detail finer than a
// vertex).
V3f mean_albedo(const Material& m);

// The mean over [x - w/2, x + w/2] of the square wave that is +1 on [2kh, (2k+1)h) and -1
// on [(2k+1)h, (2k+2)h): the 1D factor of the tiles, in closed form (w = 0: its value at
// x).
double box_filtered_square_wave(double x, double h, double w);
// The same with the residual of a box wider than two periods faded out (the mean, 0, is
// reached at four periods); NaN or infinite widths give 0.
double filtered_square_wave(double x, double h, double w);

}  // namespace wt
