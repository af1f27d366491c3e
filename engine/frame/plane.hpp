#pragma once
// A 2D array of one per-pixel quantity (colour, depth, id, ...), row-major, y down.
#include <cassert>
#include <cstddef>
#include <vector>

namespace wt {

template <class T>
class Plane {
 public:
  Plane() = default;
  // Zero-filled (Imath's vectors leave their components uninitialised by default).
  Plane(int width, int height)
      : width_(width), height_(height), data_(count(width, height), T(0)) {}
  Plane(int width, int height, const T& fill)
      : width_(width), height_(height), data_(count(width, height), fill) {}

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  T& operator()(int x, int y) { return data_[index(x, y)]; }
  const T& operator()(int x, int y) const { return data_[index(x, y)]; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  void fill(const T& value) { data_.assign(data_.size(), value); }
  std::size_t bytes() const { return data_.size() * sizeof(T); }

 private:
  static std::size_t count(int w, int h) {
    return static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  }
  std::size_t index(int x, int y) const {
    assert(x >= 0 && y >= 0 && x < width_ && y < height_);
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  int width_ = 0;
  int height_ = 0;
  std::vector<T> data_;
};

}  // namespace wt
