#include "tools/walkthrough/bench_quality.hpp"

#include "engine/aqm/animation_quality_metric.hpp"
#include "engine/filter/filter_quality.hpp"
#include "engine/util/error.hpp"
#include "io/exr_io.hpp"
#include "tools/walkthrough/exr_velocity.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

namespace wt {

std::vector<ModeError> compare_to_reference(const OutputPattern& reference,
                                            const std::vector<OutputPattern>& tests,
                                            int first, int last,
                                            const ViewingConditions& viewing,
                                            int threads) {
  std::vector<ModeError> out(tests.size());
  std::vector<double> mse_sum(tests.size(), 0.0);
  for (ModeError& e : out) e.min_psnr_db = 99;
  std::unique_ptr<AnimationQualityMetric> metric;
  const float exposure = static_cast<float>(viewing.exposure);
  for (int i = first; i <= last; ++i) {
    const std::string ref_file = reference.path(i);
    const ExrImage ref = read_exr(ref_file);
    const Plane<V2f> velocity = exr_velocity(ref, "'" + ref_file + "'");
    if (!metric)
      metric = std::make_unique<AnimationQualityMetric>(
          ref.color.width(), ref.color.height(), viewing, threads);
    for (std::size_t m = 0; m < tests.size(); ++m) {
      const std::string file = tests[m].path(i);
      const Plane<V3f> test = read_exr(file).color;
      if (test.width() != ref.color.width() || test.height() != ref.color.height())
        throw Error("'" + file + "': its size differs from the reference frame's ('" +
                    ref_file + "')");
      const double psnr = display_psnr(ref.color, test, nullptr, exposure);
      ModeError& e = out[m];
      e.min_psnr_db = std::min(e.min_psnr_db, psnr);
      mse_sum[m] +=
          std::pow(10.0, -psnr / 10.0);  // back to the mean squared error of the frame
      const double share = metric->compare(ref.color, test, velocity).share_above_1jnd;
      e.share_above_1jnd += share;
      e.frame_shares.push_back(share);
      if (share > e.max_share_above_1jnd || e.worst_frame < 0)
        e.max_share_above_1jnd = share, e.worst_frame = i;
    }
  }
  const double n = static_cast<double>(last - first + 1);
  for (std::size_t m = 0; m < tests.size(); ++m) {
    out[m].share_above_1jnd /= n;
    out[m].psnr_db = std::min(99.0, -10.0 * std::log10(mse_sum[m] / n));
  }
  return out;
}

}  // namespace wt
