#pragma once
/// @file
/// A list of at most Capacity values stored inline (no heap), e.g. a cell's neighbours.

#include <array>
#include <cstddef>

#include "deltaarray/core/error.hpp"

namespace deltaarray {

/// Inline list with a compile-time capacity; iterable, never allocates.
template <typename T, std::size_t Capacity>
class FixedList {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  /// Appends @p v. @throws invalid_argument when full.
  void push_back(const T& v) {
    DELTAARRAY_CHECK(size_ < Capacity,
                     "FixedList::push_back: capacity " << Capacity << " exceeded");
    data_[size_++] = v;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const {
    DELTAARRAY_ASSERT(i < size_);
    return data_[i];
  }
  const T* begin() const { return data_.data(); }
  const T* end() const { return data_.data() + size_; }
  bool contains(const T& v) const {
    for (const T& x : *this)
      if (x == v) return true;
    return false;
  }

 private:
  std::array<T, Capacity> data_{};
  std::size_t size_ = 0;
};

}  // namespace deltaarray
