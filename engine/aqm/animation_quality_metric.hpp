#pragma once
// The Animation Quality Metric (the paper, section 5.2): per pixel, the probability that
// an observer watching the animation sees the difference between two versions of a frame.
// Daly's VDP in Eriksson's form, with the Kelly-Daly spatio-velocity CSF read at each
// pixel's retinal velocity. Stages: display model -> luminance -> amplitude non-linearity
// -> Cortex transform -> global contrast -> CSF -> mutual masking -> probability
// summation.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "engine/aqm/probability_summation.hpp"
#include "engine/aqm/viewing_conditions.hpp"
#include "engine/frame/plane.hpp"
#include "engine/util/vector.hpp"

namespace wt {

struct AqmResult {
  Plane<float> probability;  // P in [0, 1] per pixel
  Plane<float> jnd;          // log(1 - P) / log(0.25), kept exact where P rounds to 1
  double max_probability = 0;
  double mean_probability = 0;
  double share_above_1jnd = 0;  // share of pixels with P >= 0.75 (1 JND)
  double share_above_2jnd = 0;  // share of pixels with P >= 0.9375 (2 JND)
};

class AnimationQualityMetric {
 public:
  // Plans the FFTs and builds the filter bank for width x height frames (the costly part;
  // make one and reuse it). threads: 1 or 2; the result does not depend on it (one
  // thread holds half the scratch).
  // Throws wt::Error for a size < 1 or invalid viewing conditions.
  AnimationQualityMetric(int width, int height, const ViewingConditions& viewing = {},
                         int threads = 2);
  ~AnimationQualityMetric();
  AnimationQualityMetric(const AnimationQualityMetric&) = delete;
  AnimationQualityMetric& operator=(const AnimationQualityMetric&) = delete;

  // reference and test: linear RGB as rendered (the display model applies exposure and
  // the clamp); velocity: the image velocity of each pixel in pixels per frame, x right,
  // y down. Throws wt::Error on a size other than the metric's or a NaN / Inf anywhere.
  // One compare at a time per instance (it reuses its buffers); instances are
  // independent.
  AqmResult compare(const Plane<V3f>& reference, const Plane<V3f>& test,
                    const Plane<V2f>& velocity);
  // The same with one velocity for every pixel.
  AqmResult compare(const Plane<V3f>& reference, const Plane<V3f>& test, V2f velocity);

  int width() const;
  int height() const;
  const ViewingConditions& viewing() const;

  // Bytes a metric for width x height on `threads` threads holds while it compares,
  // result planes included (FFTW's plans themselves are a few KiB more), known before
  // it is built. One thread holds one lane's scratch planes, not two (41.8 MiB less at
  // 1920x1080).
  static std::size_t working_set_bytes(int width, int height, int threads = 2);
  // Of those, the scratch that release_scratch() frees, and what stays: the filter bank
  // and the tables (the tables' sizes depend only on their constant ranges). The rest
  // is the result's two planes.
  static std::size_t scratch_bytes(int width, int height, int threads = 2);
  static std::size_t resident_bytes(int width, int height);
  // The scratch is allocated by the first compare (so that a metric made early holds
  // none until it is used) and kept for the next; release_scratch() frees it until the
  // next compare: for a caller that compares seldom and needs the bytes in between (the
  // segment analysis, whose warps' scratch takes turns with it). The results do not
  // change.
  void release_scratch();
  // What this instance holds now plus the result planes of one compare.
  std::size_t allocated_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wt
