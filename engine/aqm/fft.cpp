#include "engine/aqm/fft.hpp"

#include <fftw3.h>

#include <new>
#include <string>

#include "engine/util/error.hpp"

namespace wt {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

template <class T>
FftArray<T>::FftArray(std::size_t n) : size_(n) {
  data_ = static_cast<T*>(fftwf_malloc(n * sizeof(T) > 0 ? n * sizeof(T) : 1));
  if (!data_) throw std::bad_alloc();
}

template <class T>
FftArray<T>::~FftArray() {
  if (data_) fftwf_free(data_);
}

template <class T>
FftArray<T>& FftArray<T>::operator=(FftArray&& o) noexcept {
  if (this != &o) {
    if (data_) fftwf_free(data_);
    data_ = o.data_;
    size_ = o.size_;
    o.data_ = nullptr;
    o.size_ = 0;
  }
  return *this;
}

template class FftArray<float>;
template class FftArray<std::complex<float>>;

namespace {
fftwf_complex* as_fftw(std::complex<float>* p) {
  return reinterpret_cast<fftwf_complex*>(p);
}
}  // namespace

RealFft2d::RealFft2d(int width, int height) : width_(width), height_(height) {
  // Scratch arrays only for planning: FFTW_ESTIMATE does not touch them, and the plans
  // are later executed on the caller's arrays (same alignment from fftwf_malloc).
  FftArray<float> real(real_count());
  FftArray<std::complex<float>> bins(bin_count());
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  forward_ = fftwf_plan_dft_r2c_2d(height, width, real.data(), as_fftw(bins.data()),
                                   FFTW_ESTIMATE);
  inverse_ = fftwf_plan_dft_c2r_2d(height, width, as_fftw(bins.data()), real.data(),
                                   FFTW_ESTIMATE);
  if (!forward_ || !inverse_) {
    if (forward_) fftwf_destroy_plan(forward_);
    if (inverse_) fftwf_destroy_plan(inverse_);
    throw Error("aqm: FFTW could not plan a " + std::to_string(width) + "x" +
                std::to_string(height) + " transform");
  }
}

RealFft2d::~RealFft2d() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  fftwf_destroy_plan(forward_);
  fftwf_destroy_plan(inverse_);
}

void RealFft2d::forward(const float* in, std::complex<float>* out) const {
  // Out-of-place r2c leaves its input intact (FFTW's default for r2c).
  fftwf_execute_dft_r2c(forward_, const_cast<float*>(in), as_fftw(out));
}

void RealFft2d::inverse(std::complex<float>* in, float* out) const {
  fftwf_execute_dft_c2r(inverse_, as_fftw(in), out);
}

}  // namespace wt
