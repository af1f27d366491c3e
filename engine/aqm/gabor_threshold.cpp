#include "engine/aqm/gabor_threshold.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/aqm/spatio_velocity_csf.hpp"

namespace wt {

int gabor_image_size(const GaborStimulus& s, double ppd) {
  const int n = static_cast<int>(std::ceil(6.0 * s.sigma_deg * ppd));
  return std::max(16, n + (n & 1));
}

Plane<V3f> gabor_image(const GaborStimulus& s, double contrast, double ppd, int size) {
  Plane<V3f> image(size, size, V3f(0, 0, 0));
  const double theta = s.orientation_deg * std::numbers::pi / 180.0;
  const double c = std::cos(theta), sn = std::sin(theta);
  // The envelope's centre and a crest of the carrier on a pixel centre, so the sampled
  // peak contrast is the nominal one.
  const double centre = 0.5 * size + 0.5;
  const double sigma_px = s.sigma_deg * ppd;
  const double k = 2.0 * std::numbers::pi * s.frequency_cpd / ppd;  // rad per pixel
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double dx = x + 0.5 - centre, dy = y + 0.5 - centre;
      const double envelope =
          std::exp(-(dx * dx + dy * dy) / (2.0 * sigma_px * sigma_px));
      const auto v = static_cast<float>(
          s.background * (1.0 + contrast * std::cos(k * (c * dx + sn * dy)) * envelope));
      image(x, y) = V3f(v, v, v);
    }
  return image;
}

Plane<V3f> uniform_image(double value, int size) {
  const auto v = static_cast<float>(value);
  return Plane<V3f>(size, size, V3f(v, v, v));
}

ThresholdMeasurement detection_threshold(const GaborStimulus& s,
                                         const ViewingConditions& viewing, double target,
                                         int threads) {
  const int size = gabor_image_size(s, viewing.ppd);
  AnimationQualityMetric metric(size, size, viewing, threads);
  const Plane<V3f> field = uniform_image(s.background, size);
  const double theta = s.orientation_deg * std::numbers::pi / 180.0;
  const double px_per_frame = s.velocity_deg_s * viewing.ppd / viewing.fps;
  const V2f velocity(static_cast<float>(px_per_frame * std::cos(theta)),
                     static_cast<float>(px_per_frame * std::sin(theta)));
  // Work in S = -ln(1 - P), which grows as contrast^3.5 while the response is linear.
  const double goal = -std::log1p(-target);
  const double max_contrast = std::min(1.0, 1.0 / s.background - 1.0);
  ThresholdMeasurement m;
  auto evaluate = [&](double contrast) {
    ++m.evaluations;
    const AqmResult r =
        metric.compare(field, gabor_image(s, contrast, viewing.ppd, size), velocity);
    double peak = 0;
    for (std::size_t i = 0; i < r.jnd.size(); ++i)
      peak = std::max(peak, static_cast<double>(r.jnd[i]));
    return peak * std::log(4.0);
  };
  double c = std::clamp(
      1.0 / csf_for_image_velocity(s.frequency_cpd, s.velocity_deg_s, viewing.tracking),
      1e-4, max_contrast);
  double sv = evaluate(c);
  double slope = 3.5, prev_c = 0, prev_s = 0;
  for (int i = 0; i < 16; ++i) {
    if (std::abs(probability_from_sum(sv) - target) < 1e-4) break;
    double next;
    if (sv <= 0) {
      next = c * 4.0;
    } else {
      if (prev_s > 0 && prev_c != c)
        slope = std::clamp(std::log(sv / prev_s) / std::log(c / prev_c), 1.0, 8.0);
      next = c * std::exp(std::log(goal / sv) / slope);
    }
    next = std::min(next, max_contrast);
    if (next == c) break;  // pinned at the largest displayable contrast
    prev_c = c;
    prev_s = sv;
    c = next;
    sv = evaluate(c);
  }
  m.contrast = c;
  m.probability = probability_from_sum(sv);
  m.detectable = std::abs(m.probability - target) < 1e-3;
  return m;
}

}  // namespace wt
