#include "engine/aqm/display_model.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/util/error.hpp"

namespace wt {
namespace {

template <class V, int N>
void check(const Plane<V>& p, std::string_view what) {
  for (int y = 0; y < p.height(); ++y)
    for (int x = 0; x < p.width(); ++x) {
      const V& v = p(x, y);
      for (int i = 0; i < N; ++i)
        if (!std::isfinite(v[i])) {
          std::ostringstream s;
          s << "aqm: " << what << " has a non-finite value (" << v[i] << ") at pixel ("
            << x << ", " << y << "), component " << i << "; NaN and Inf are refused";
          throw Error(s.str());
        }
    }
}

}  // namespace

double reflected_luminance(double ambient_lux) {
  return kScreenReflectance * ambient_lux / std::numbers::pi;
}

DisplayModel DisplayModel::of(const ViewingConditions& v) {
  DisplayModel d;
  d.exposure = static_cast<float>(v.exposure);
  d.peak = static_cast<float>(v.peak_luminance);
  d.black = static_cast<float>(v.black_level);
  d.reflected = static_cast<float>(reflected_luminance(v.ambient_lux));
  return d;
}

void require_finite(const Plane<V3f>& image, std::string_view what) {
  check<V3f, 3>(image, what);
}
void require_finite(const Plane<V2f>& velocity, std::string_view what) {
  check<V2f, 2>(velocity, what);
}

}  // namespace wt
