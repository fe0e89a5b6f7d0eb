#pragma once
// FixedVector<T, N>: a vector whose capacity lives in the type, storage inline,
// never allocating. FixedVectorView<T> is the capacity-erased view that
// functions take, so they need no template parameter for N (the ETL pattern).
// push_back on a full vector returns false instead of growing: the caller
// decides what running out of room means.
#include <array>
#include <cassert>
#include <cstddef>
#include <span>

namespace ovicut {

template <typename T>
class FixedVectorView {
 public:
  FixedVectorView(T* data, std::size_t* size, std::size_t capacity) : data_(data), size_(size), capacity_(capacity) {}
  [[nodiscard]] std::size_t size() const { return *size_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] bool empty() const { return *size_ == 0; }
  [[nodiscard]] bool full() const { return *size_ == capacity_; }
  bool push_back(const T& v) {
    if (*size_ == capacity_) return false;
    data_[(*size_)++] = v;
    return true;
  }
  void clear() { *size_ = 0; }
  T& operator[](std::size_t i) {
    assert(i < *size_);
    return data_[i];
  }
  const T& operator[](std::size_t i) const {
    assert(i < *size_);
    return data_[i];
  }
  T* begin() { return data_; }
  T* end() { return data_ + *size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + *size_; }
  std::span<T> span() { return {data_, *size_}; }

 private:
  T* data_;
  std::size_t* size_;
  std::size_t capacity_;
};

template <typename T, std::size_t N>
class FixedVector {
 public:
  static constexpr std::size_t kCapacity = N;
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] static constexpr std::size_t capacity() { return N; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == N; }
  bool push_back(const T& v) {
    if (size_ == N) return false;
    data_[size_++] = v;
    return true;
  }
  void pop_back() {
    assert(size_ > 0);
    --size_;
  }
  void clear() { size_ = 0; }
  T& operator[](std::size_t i) {
    assert(i < size_);
    return data_[i];
  }
  const T& operator[](std::size_t i) const {
    assert(i < size_);
    return data_[i];
  }
  T& back() {
    assert(size_ > 0);
    return data_[size_ - 1];
  }
  T* begin() { return data_.data(); }
  T* end() { return data_.data() + size_; }
  const T* begin() const { return data_.data(); }
  const T* end() const { return data_.data() + size_; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::span<const T> span() const { return {data_.data(), size_}; }
  FixedVectorView<T> view() { return FixedVectorView<T>(data_.data(), &size_, N); }

 private:
  std::array<T, N> data_{};
  std::size_t size_ = 0;
};

}  // namespace ovicut
