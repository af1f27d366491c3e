#include "engine/aqm/mirror_padding.hpp"

#include <initializer_list>

namespace wt {

int fast_fft_size(int n) {
  for (int m = n < 1 ? 1 : n;; ++m) {
    int r = m;
    for (int f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

int mirror_index(int p, int n) {
  const int period = 2 * n;
  int x = (p - kMirrorMargin) % period;
  if (x < 0) x += period;
  return x < n ? x : period - 1 - x;
}

}  // namespace wt
