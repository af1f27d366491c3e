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
  Plane(int width, int height, const T& fill = T{})
      : width_(width), height_(height), data_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill) {}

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
  std::size_t index(int x, int y) const {
    assert(x >= 0 && y >= 0 && x < width_ && y < height_);
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  int width_ = 0;
  int height_ = 0;
  std::vector<T> data_;
};

}  // namespace wt
