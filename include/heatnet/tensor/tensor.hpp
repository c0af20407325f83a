#pragma once
// Tensor: a shape, an element type and a byte range of a device Buffer. Contiguous, row-major
// (NCHW for images). Copies share storage; clone() copies the data.
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "heatnet/gpu/buffer.hpp"

namespace heatnet {

enum class DType : uint8_t { F32, I32, U8, F16, I64 };
size_t dtype_bytes(DType t);
const char* dtype_name(DType t);

template <class T> constexpr DType dtype_of();
template <> constexpr DType dtype_of<float>() { return DType::F32; }
template <> constexpr DType dtype_of<int32_t>() { return DType::I32; }
template <> constexpr DType dtype_of<uint8_t>() { return DType::U8; }
template <> constexpr DType dtype_of<int64_t>() { return DType::I64; }

using Shape = std::vector<int64_t>;
std::string shape_string(const Shape& s);
int64_t shape_numel(const Shape& s);

class Tensor {
 public:
  Tensor() = default;
  // Uninitialised storage on the global device.
  explicit Tensor(Shape shape, DType dtype = DType::F32);
  Tensor(gpu::Device& device, Shape shape, DType dtype = DType::F32);

  static Tensor zeros(Shape shape, DType dtype = DType::F32);
  static Tensor full(Shape shape, float value);
  template <class T>
  static Tensor from(Shape shape, std::span<const T> values) {
    Tensor t(std::move(shape), dtype_of<T>());
    t.check_count(values.size());
    t.upload(values.data());
    return t;
  }
  template <class T>
  static Tensor from(Shape shape, const std::vector<T>& values) {
    return from<T>(std::move(shape), std::span<const T>(values));
  }

  bool defined() const { return storage_ != nullptr; }
  const Shape& shape() const { return shape_; }
  int64_t dim(int i) const;  // negative counts from the end
  int rank() const { return static_cast<int>(shape_.size()); }
  int64_t numel() const { return shape_numel(shape_); }
  DType dtype() const { return dtype_; }
  uint64_t bytes() const { return static_cast<uint64_t>(numel()) * dtype_bytes(dtype_); }
  gpu::BufferSpan span() const;
  const std::shared_ptr<gpu::Buffer>& storage() const { return storage_; }
  uint64_t offset() const { return offset_; }

  // Same storage, new shape with the same element count (-1 infers one dimension).
  Tensor reshape(Shape shape) const;
  // Rows [begin, end) of the first dimension, sharing storage.
  Tensor slice_rows(int64_t begin, int64_t end) const;
  Tensor clone() const;

  void upload(const void* data);            // numel() elements of dtype()
  void download(void* data) const;          // waits for the work that wrote the tensor
  template <class T>
  std::vector<T> to_vector() const {
    check_dtype(dtype_of<T>());
    std::vector<T> out(static_cast<size_t>(numel()));
    download(out.data());
    return out;
  }

 private:
  void check_count(size_t n) const;
  void check_dtype(DType t) const;

  Shape shape_;
  DType dtype_ = DType::F32;
  std::shared_ptr<gpu::Buffer> storage_;
  uint64_t offset_ = 0;
};

}  // namespace heatnet
