// Channel concat and slice as buffer copies: within one sample, a run of channels is
// contiguous, so each (sample, part) pair is one copy at memcpy speed and with no binding limit.
#include "heatnet/ops/channels.hpp"

#include <string>

#include "heatnet/gpu/stream.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"

namespace heatnet::ops {

using namespace detail;

namespace {

// Copies channels [src_c0, src_c0 + c) of every sample of src to [dst_c0, ...) of dst.
void copy_channels(const Tensor& src, int64_t src_c0, const Tensor& dst, int64_t dst_c0, int64_t c) {
  const uint64_t inner = nc_inner(src, "copy_channels").inner;
  const uint64_t n = uint64_t(src.dim(0)), src_c = uint64_t(src.dim(1)), dst_c = uint64_t(dst.dim(1));
  const uint64_t bytes = uint64_t(c) * inner * 4;
  if (bytes == 0) return;
  gpu::Stream& s = device_of(src).stream();
  gpu::BufferSpan from = src.span(), to = dst.span();
  for (uint64_t i = 0; i < n; ++i)
    s.copy(from.sub((i * src_c + uint64_t(src_c0)) * inner * 4, bytes), to.sub((i * dst_c + uint64_t(dst_c0)) * inner * 4, bytes));
}

Shape with_channels(Shape s, int64_t c) {
  s[1] = c;
  return s;
}

}  // namespace

Tensor channel_concat(const std::vector<Tensor>& parts) {
  const char* op = "channel_concat";
  if (parts.empty()) fail(op, "no tensors to concatenate");
  int64_t total = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    require_f32(parts[i], op, "part");
    nc_inner(parts[i], op, "part");
    if (parts[i].rank() != parts[0].rank() || with_channels(parts[i].shape(), 0) != with_channels(parts[0].shape(), 0))
      fail(op, "part " + std::to_string(i) + " " + shape_string(parts[i].shape()) + " differs from part 0 " +
                   shape_string(parts[0].shape()) + " outside dimension 1");
    total += parts[i].dim(1);
  }
  Tensor out(device_of(parts[0]), with_channels(parts[0].shape(), total));
  int64_t c0 = 0;
  for (const Tensor& p : parts) {
    copy_channels(p, 0, out, c0, p.dim(1));
    c0 += p.dim(1);
  }
  return out;
}

std::vector<Tensor> channel_concat_backward(const Tensor& grad_out, const std::vector<int64_t>& channels) {
  const char* op = "channel_concat_backward";
  require_f32(grad_out, op, "grad_out");
  nc_inner(grad_out, op, "grad_out");
  int64_t total = 0;
  for (int64_t c : channels) {
    if (c < 0) fail(op, "negative channel count");
    total += c;
  }
  if (total != grad_out.dim(1))
    fail(op, "channel counts add up to " + std::to_string(total) + ", grad_out " + shape_string(grad_out.shape()) +
                 " has " + std::to_string(grad_out.dim(1)));
  std::vector<Tensor> out;
  int64_t c0 = 0;
  for (int64_t c : channels) {
    out.push_back(channel_slice(grad_out, c0, c0 + c));
    c0 += c;
  }
  return out;
}

Tensor channel_slice(const Tensor& x, int64_t begin, int64_t end) {
  const char* op = "channel_slice";
  require_f32(x, op, "x");
  nc_inner(x, op, "x");
  if (begin < 0 || end > x.dim(1) || begin > end)
    fail(op, "channels [" + std::to_string(begin) + ", " + std::to_string(end) + ") out of range for " +
                 shape_string(x.shape()));
  Tensor out(device_of(x), with_channels(x.shape(), end - begin));
  copy_channels(x, begin, out, 0, end - begin);
  return out;
}

Tensor channel_slice_backward(const Tensor& grad_out, int64_t channels, int64_t begin) {
  const char* op = "channel_slice_backward";
  require_f32(grad_out, op, "grad_out");
  nc_inner(grad_out, op, "grad_out");
  if (begin < 0 || begin + grad_out.dim(1) > channels)
    fail(op, "grad_out " + shape_string(grad_out.shape()) + " at channel " + std::to_string(begin) +
                 " does not fit in " + std::to_string(channels) + " channels");
  Tensor dx(device_of(grad_out), with_channels(grad_out.shape(), channels));
  if (dx.numel()) device_of(dx).stream().fill(dx.span(), 0);
  copy_channels(grad_out, 0, dx, begin, grad_out.dim(1));
  return dx;
}

}  // namespace heatnet::ops
