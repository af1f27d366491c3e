#pragma once
// A positive function tabulated at 2^k points per octave and read by linear
// interpolation. The grid is the set of floats whose bit patterns differ by 2^(23 - k),
// so the index and the interpolation weight come from the argument's bits: no log per
// lookup.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wt {

class OctaveTable {
 public:
  OctaveTable() = default;

  // Samples f on [lo, hi] (0 < lo < hi, finite) at 2^octave_bits points per octave.
  template <class F>
  OctaveTable(float lo, float hi, int octave_bits, F f)
      : lo_(lo),
        hi_(hi),
        shift_(23u - static_cast<std::uint32_t>(octave_bits)),
        mask_((1u << shift_) - 1u),
        unit_(1.0f / static_cast<float>(1u << shift_)) {
    lo_bits_ = std::bit_cast<std::uint32_t>(lo) & ~mask_;
    const std::uint32_t last = (std::bit_cast<std::uint32_t>(hi) - lo_bits_) >> shift_;
    values_.resize(static_cast<std::size_t>(last) + 2);
    for (std::size_t i = 0; i < values_.size(); ++i) {
      const float x =
          std::bit_cast<float>(lo_bits_ + (static_cast<std::uint32_t>(i) << shift_));
      values_[i] = static_cast<float>(f(static_cast<double>(x)));
    }
  }

  // x is clamped to [lo, hi].
  float operator()(float x) const {
    x = std::min(std::max(x, lo_), hi_);
    const std::uint32_t d = std::bit_cast<std::uint32_t>(x) - lo_bits_;
    const std::uint32_t i = d >> shift_;
    const float w = static_cast<float>(d & mask_) * unit_;
    const float a = values_[i];
    return a + w * (values_[i + 1] - a);
  }

  std::size_t bytes() const { return values_.size() * sizeof(float); }

 private:
  float lo_ = 1, hi_ = 1;
  std::uint32_t shift_ = 16, mask_ = 0xffff;
  float unit_ = 1.0f / 65536.0f;
  std::uint32_t lo_bits_ = 0;
  std::vector<float> values_;
};

}  // namespace wt
