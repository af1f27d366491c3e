#pragma once
// The few FFTW pieces the metric uses: SIMD-aligned arrays and one pair of
// single-precision 2D real plans, made once with FFTW_ESTIMATE (deterministic:
// FFTW_MEASURE may pick a different algorithm, and different rounding, on every run) and
// executed on any array of the same size and alignment, from any thread.
#include <complex>
#include <cstddef>
#include <mutex>

struct fftwf_plan_s;

namespace wt {

// FFTW's planner is not thread safe; every plan made or destroyed in the process should
// hold this lock.
std::mutex& fftw_planner_mutex();

// An fftwf_malloc'ed array (the alignment FFTW's SIMD code wants, identical for all).
template <class T>
class FftArray {
 public:
  FftArray() = default;
  explicit FftArray(std::size_t n);
  ~FftArray();
  FftArray(FftArray&& o) noexcept : data_(o.data_), size_(o.size_) {
    o.data_ = nullptr;
    o.size_ = 0;
  }
  FftArray& operator=(FftArray&& o) noexcept;
  FftArray(const FftArray&) = delete;
  FftArray& operator=(const FftArray&) = delete;
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::size_t bytes() const { return size_ * sizeof(T); }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

extern template class FftArray<float>;
extern template class FftArray<std::complex<float>>;

// Real <-> half-complex 2D transforms of width x height (row-major, height rows of
// width / 2 + 1 bins). Unnormalised, as FFTW: inverse(forward(x)) = width * height * x.
class RealFft2d {
 public:
  RealFft2d(int width, int height);
  ~RealFft2d();
  RealFft2d(const RealFft2d&) = delete;
  RealFft2d& operator=(const RealFft2d&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t real_count() const {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }
  std::size_t bin_count() const {
    return static_cast<std::size_t>(height_) * static_cast<std::size_t>(width_ / 2 + 1);
  }

  void forward(const float* in, std::complex<float>* out) const;
  // Overwrites `in` (FFTW's multi-dimensional c2r cannot preserve its input).
  void inverse(std::complex<float>* in, float* out) const;

 private:
  int width_, height_;
  fftwf_plan_s* forward_ = nullptr;
  fftwf_plan_s* inverse_ = nullptr;
};

}  // namespace wt
