// A list whose elements outlive clear(): the per-cycle path refills the same elements every cycle,
// so elements that own buffers (polytopes, vectors) keep their capacity and nothing is allocated
// once the list has been as long as it gets.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace cellwatch {

template <typename T>
class ReusableList {
 public:
  void clear() { size_ = 0; }
  // The next element, default-constructed only the first time the list reaches this length. Its
  // previous content is still there: the caller overwrites (or clears) it.
  T& push() {
    if (size_ == items_.size()) items_.emplace_back();
    return items_[size_++];
  }
  void pop() { --size_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return items_[i]; }
  const T& operator[](std::size_t i) const { return items_[i]; }
  T& back() { return items_[size_ - 1]; }
  std::span<T> items() { return {items_.data(), size_}; }
  std::span<const T> items() const { return {items_.data(), size_}; }
  auto begin() { return items_.begin(); }
  auto end() { return items_.begin() + static_cast<std::ptrdiff_t>(size_); }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.begin() + static_cast<std::ptrdiff_t>(size_); }

 private:
  std::vector<T> items_;
  std::size_t size_ = 0;
};

}  // namespace cellwatch
