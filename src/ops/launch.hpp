#pragma once
// Private helpers shared by the op host files: shape checks with heatnet::Error messages and
// a one-call dispatch over a flat element count on the tensor's own device stream.
#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <string>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops::detail {

inline void require(bool ok, const char* op, const std::string& what) {
  if (!ok) throw Error(std::string(op) + ": " + what);
}

inline void check_dtype(const Tensor& t, DType want, const char* op, const char* what) {
  require(t.defined(), op, std::string(what) + " is undefined");
  require(t.dtype() == want, op,
          std::string(what) + " must be " + dtype_name(want) + ", got " + dtype_name(t.dtype()));
}

inline void check_rank(const Tensor& t, int rank, const char* op, const char* what) {
  require(t.rank() == rank, op,
          std::string(what) + " must have rank " + std::to_string(rank) + ", got " + shape_string(t.shape()));
}

inline void check_same_shape(const Tensor& a, const Tensor& b, const char* op, const char* wa, const char* wb) {
  require(a.shape() == b.shape(), op,
          std::string(wa) + " " + shape_string(a.shape()) + " and " + wb + " " + shape_string(b.shape()) +
              " must have the same shape");
}

inline gpu::Device& device_of(const Tensor& t) { return t.storage()->device(); }
inline gpu::Stream& stream_of(const Tensor& t) { return device_of(t).stream(); }

// One dispatch of `shader` covering `count` invocations (nothing when count is 0).
template <class Push>
void launch(const Tensor& on, const char* shader, std::initializer_list<gpu::Arg> args, const Push& push,
            uint64_t count) {
  if (count == 0) return;
  gpu::Device& dev = device_of(on);
  gpu::Kernel& k = dev.kernels().get(shader);
  dev.stream().dispatch(k, args, push, dev.stream().groups_for(k, count));
}

inline void launch(const Tensor& on, const char* shader, std::initializer_list<gpu::Arg> args, uint64_t count) {
  if (count == 0) return;
  gpu::Device& dev = device_of(on);
  gpu::Kernel& k = dev.kernels().get(shader);
  dev.stream().dispatch(k, args, dev.stream().groups_for(k, count));
}

inline uint32_t u32(int64_t v) { return static_cast<uint32_t>(v); }

// Kernels here index from the start of their binding, and a binding's offset must meet the
// device's storage alignment: a view that starts elsewhere (a row slice) is copied first.
inline Tensor binding_aligned(const Tensor& t) {
  if (!t.defined() || t.numel() == 0) return t;
  uint64_t offset = t.storage()->offset() + t.offset();
  return offset % device_of(t).profile().storage_offset_alignment ? t.clone() : t;
}

// A binding may not exceed maxStorageBufferRange (128 MiB on lavapipe), so ops dispatch over
// pieces: elementwise ops by element ranges, per-pixel ops by batch rows.

// Elements per piece: a multiple of 65536, so piece offsets stay aligned and reduce groups whole.
inline int64_t chunk_elements(const Tensor& t) {
  uint64_t n = device_of(t).profile().max_storage_range / dtype_bytes(t.dtype());
  return int64_t(std::max<uint64_t>(n / 65536 * 65536, 65536));
}
inline Tensor flat_range(const Tensor& t, int64_t begin, int64_t end) {
  return t.reshape({t.numel()}).slice_rows(begin, end);
}
// Calls fn(begin, end) over [0, n) in pieces of `piece`.
template <class Fn>
void for_pieces(int64_t n, int64_t piece, Fn&& fn) {
  for (int64_t b = 0; b < n; b += piece) fn(b, std::min(n, b + piece));
}
// Batch rows per piece so that no tensor's rows (nor `extra_row_bytes`, a scratch buffer's
// bytes per row) exceed one binding.
inline int64_t batch_rows(const char* op, std::initializer_list<const Tensor*> tensors, uint64_t extra_row_bytes = 0) {
  const Tensor& first = **tensors.begin();
  uint64_t limit = device_of(first).profile().max_storage_range, widest = extra_row_bytes;
  for (const Tensor* t : tensors)
    if (t->defined() && t->numel() > 0) widest = std::max(widest, t->bytes() / uint64_t(t->dim(0)));
  require(widest <= limit, op,
          "one sample of " + shape_string(first.shape()) + " needs " + std::to_string(widest >> 20) +
              " MiB in one binding, more than " + std::to_string(limit >> 20) + " MiB");
  return widest ? std::max<int64_t>(int64_t(limit / widest), 1) : INT64_MAX;
}
inline Tensor rows_of(const Tensor& t, int64_t b, int64_t e) { return t.defined() ? t.slice_rows(b, e) : t; }

}  // namespace heatnet::ops::detail

namespace heatnet::ops::detail {
// scale * sum of x (or of x squared) over all elements, as a deterministic tree: {1} (reduce.cpp).
Tensor reduce_flat(const Tensor& x, bool square, double scale);
// The sum of `groups` groups of 2048 elements whose 256 strands a group `part` holds (made as
// reduce_flat_strands.comp makes them): reduce_flat's tree and levels, so reduce_flat's bits.
Tensor reduce_flat_from_strands(const Tensor& part, uint64_t groups);
}  // namespace heatnet::ops::detail

namespace heatnet::ops::detail {
// An (N, C, ...) tensor seen as N * inner pixels of C channels each (the channel shaders).
struct ChannelLayout {
  uint32_t C, inner, pixels;
};
inline ChannelLayout channel_layout(const Tensor& x, const char* op, const char* what) {
  require(x.rank() >= 2, op, std::string(what) + " must be (N, C, ...), got " + shape_string(x.shape()));
  int64_t C = x.dim(1), inner = 1;
  for (int i = 2; i < x.rank(); ++i) inner *= x.dim(i);
  require(C > 0 || x.numel() == 0, op, std::string(what) + " has no channels");
  // The channel shaders loop over C up to kChannelPasses times in one invocation (softmax
  // backward: 5, cross-entropy backward: 4); llvmpipe silently ends an invocation's loops after
  // 65,535 iterations, and heatnet keeps them at or below 32,768.
  constexpr int64_t kChannelPasses = 6, kMaxLoopTrips = 32768;
  require(C * kChannelPasses <= kMaxLoopTrips, op,
          std::string(what) + " has " + std::to_string(C) + " channels; the per-pixel channel loops allow at most " +
              std::to_string(kMaxLoopTrips / kChannelPasses) + " (llvmpipe's loop limit)");
  return {u32(C), u32(inner), u32(x.dim(0) * inner)};
}
// The channel shaders' QUAD variants take four consecutive pixels a lane (vec4 loads; every
// index inside their bindings is then a multiple of 4) on an (inner / 4, N) grid.
inline bool quad_pixels(const ChannelLayout& lay) { return lay.inner % 4 == 0 && lay.inner > 0; }
template <class Push>
void launch_quads(const Tensor& on, const char* shader, std::initializer_list<gpu::Arg> args, const Push& push,
                  const ChannelLayout& lay, const gpu::SpecConstants& specs = {}) {
  if (lay.pixels == 0) return;
  gpu::Device& dev = device_of(on);
  gpu::Kernel& k = dev.kernels().get(shader, specs);
  const uint32_t rows = lay.pixels / lay.inner;
  require(rows <= dev.profile().max_workgroup_count[1], "channel kernels", "batch exceeds the workgroup count");
  dev.stream().dispatch(k, args, push, {(lay.inner / 4 + 63) / 64, rows, 1});
}
// The (N, ...) shape of per-pixel values for an (N, C, ...) tensor.
inline Shape pixel_shape(const Tensor& x) {
  Shape s = x.shape();
  s.erase(s.begin() + 1);
  return s;
}
}  // namespace heatnet::ops::detail
