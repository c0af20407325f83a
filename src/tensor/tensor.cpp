#include "heatnet/tensor/tensor.hpp"

#include <bit>
#include <cstring>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"

namespace heatnet {

size_t dtype_bytes(DType t) {
  switch (t) {
    case DType::F32: case DType::I32: return 4;
    case DType::U8: return 1;
    case DType::F16: return 2;
    case DType::I64: return 8;
  }
  return 0;
}

const char* dtype_name(DType t) {
  switch (t) {
    case DType::F32: return "f32";
    case DType::I32: return "i32";
    case DType::U8: return "u8";
    case DType::F16: return "f16";
    case DType::I64: return "i64";
  }
  return "?";
}

std::string shape_string(const Shape& s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

int64_t shape_numel(const Shape& s) {
  int64_t n = 1;
  for (int64_t d : s) n *= d;
  return n;
}

static void check_shape(const Shape& s) {
  for (int64_t d : s)
    if (d < 0) throw Error("tensor shape " + shape_string(s) + " has a negative dimension");
}

Tensor::Tensor(Shape shape, DType dtype) : Tensor(gpu::Device::global(), std::move(shape), dtype) {}

Tensor::Tensor(gpu::Device& device, Shape shape, DType dtype) : shape_(std::move(shape)), dtype_(dtype) {
  check_shape(shape_);
  // Whole 32-bit words, so fills and word-wise kernels never need a ragged tail.
  storage_ = std::make_shared<gpu::Buffer>(device, std::max<uint64_t>((bytes() + 3) / 4 * 4, 4));
}

Tensor Tensor::zeros(Shape shape, DType dtype) {
  Tensor t(std::move(shape), dtype);
  t.storage_->device().stream().fill(gpu::BufferSpan(*t.storage_), 0);
  return t;
}

Tensor Tensor::full(Shape shape, float value) {
  Tensor t(std::move(shape), DType::F32);
  if (t.numel()) t.storage_->device().stream().fill(t.span(), std::bit_cast<uint32_t>(value));
  return t;
}

int64_t Tensor::dim(int i) const {
  int r = rank();
  int j = i < 0 ? i + r : i;
  if (j < 0 || j >= r) throw Error("dimension " + std::to_string(i) + " out of range for shape " + shape_string(shape_));
  return shape_[static_cast<size_t>(j)];
}

gpu::BufferSpan Tensor::span() const {
  if (!storage_) throw Error("use of an undefined tensor");
  return gpu::BufferSpan(*storage_, offset_, bytes());
}

Tensor Tensor::reshape(Shape shape) const {
  int infer = -1;
  int64_t known = 1;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] == -1) {
      if (infer >= 0) throw Error("reshape " + shape_string(shape) + ": more than one -1");
      infer = static_cast<int>(i);
    } else {
      known *= shape[i];
    }
  }
  if (infer >= 0 && known > 0) shape[static_cast<size_t>(infer)] = numel() / known;
  if (shape_numel(shape) != numel())
    throw Error("cannot reshape " + shape_string(shape_) + " to " + shape_string(shape));
  Tensor t = *this;
  t.shape_ = std::move(shape);
  return t;
}

Tensor Tensor::slice_rows(int64_t begin, int64_t end) const {
  if (rank() == 0 || begin < 0 || end > shape_[0] || begin > end)
    throw Error("slice_rows [" + std::to_string(begin) + ", " + std::to_string(end) + ") of " + shape_string(shape_));
  int64_t row = shape_[0] ? numel() / shape_[0] : 0;
  Tensor t = *this;
  t.shape_[0] = end - begin;
  t.offset_ = offset_ + static_cast<uint64_t>(begin * row) * dtype_bytes(dtype_);
  return t;
}

Tensor Tensor::clone() const {
  Tensor t(storage_->device(), shape_, dtype_);
  if (bytes()) storage_->device().stream().copy(span(), t.span());
  return t;
}

void Tensor::upload(const void* data) {
  if (bytes()) storage_->device().stream().upload(span(), data);
}

void Tensor::download(void* data) const {
  if (bytes()) storage_->device().stream().download(span(), data);
}

void Tensor::check_count(size_t n) const {
  if (static_cast<int64_t>(n) != numel())
    throw Error("tensor of shape " + shape_string(shape_) + " needs " + std::to_string(numel()) +
                " values, got " + std::to_string(n));
}

void Tensor::check_dtype(DType t) const {
  if (t != dtype_) throw Error(std::string("tensor holds ") + dtype_name(dtype_) + ", not " + dtype_name(t));
}

}  // namespace heatnet
