#pragma once
// Shared by the conv2d path files: the push-constant block (shaders/conv2d/conv_push.glsl),
// the problem geometry, bindings at aligned offsets, and batch chunking for tensors larger
// than one binding may be.
#include <cstdint>
#include <functional>
#include <optional>

#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/ops/conv2d.hpp"

namespace heatnet::ops::conv {

struct ConvPush {
  uint32_t N, C, H, W;
  uint32_t K, P, Q, R;
  uint32_t S;
  int32_t sh, sw, ph, pw, dh, dw;
  uint32_t off0, off1, off2, off3;
  uint32_t cols, split_rows, splits, has_bias, count;
};
static_assert(sizeof(ConvPush) == 96, "must match conv_push.glsl");

// Push block of the shifted-pack kernels (shaders/conv2d/tap_push.glsl).
struct TapPush {
  uint32_t N, C, Cp, H, W, Hp;
  uint32_t K, P, Q, Q4v, R, S;
  int32_t sh, sw, dh, dw, ph, pw;
  uint32_t off0, off1, off2;
  uint32_t cols, split_rows, flags;
};
static_assert(sizeof(TapPush) == 96, "must match tap_push.glsl");

struct Geometry {
  int64_t N, C, H, W, K, R, S, P, Q;
  Conv2dParams p;
  int64_t crs() const { return C * R * S; }
  // The push block with sizes and strides filled in; N and offsets are set per dispatch.
  ConvPush push() const;
};
Geometry geometry(const Shape& x, const Shape& w, const Conv2dParams& params);

// A tensor's element range [first, first + count) bound from an offset the device accepts
// for storage and texel bindings; `off` is the element offset of `first` inside the binding.
struct Bound {
  gpu::BufferSpan span;
  uint32_t off = 0;
};
Bound bind(const Tensor& t, int64_t first = 0, int64_t count = -1);

// Images per dispatch so that `per_image_elems` floats (the largest per-image binding) and
// `per_image_groups` workgroups along x stay inside the device's limits.
int64_t batch_chunk(const gpu::DeviceProfile& prof, int64_t N, int64_t per_image_elems, int64_t per_image_groups);

// llvmpipe ends any shader invocation's loops after 65535 iterations in all (its loop
// limiter counts every back-edge of every loop and is never reset), silently truncating
// long reductions. Kernels are split so one invocation iterates at most this often.
constexpr int64_t kMaxLoopTrips = 32768;
// Throws InputError when a kernel cannot be split below the limit on this device.
void check_loop_trips(const gpu::Device& dev, int64_t trips, const char* what);

// Split-K reductions (grad-weight, grad-bias): for each batch chunk [n0, n0 + nb) of N
// images, `fn` records kernels that write `splits` partial slices of out.numel() elements
// from element `out_off` of `part` (slice z at out_off + z * out.numel()). With one slice in
// all, `part` is `out` itself; otherwise reduce_splits adds the slices in a fixed order.
// `splits` is at least `min_splits` (the loop-trip limit) and lowered towards it to keep
// the partials inside one binding; chunks whose partials still do not fit together are
// reduced in groups, each group's sum added to the previous ones in order.
using SplitFn = std::function<void(int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t splits)>;
// Floats one binding may hold, less room for the alignment slack a binding may start with;
// tests lower it (ops::detail::set_chunk_elements_for_testing) to reach the chunked paths.
int64_t binding_elements(const gpu::DeviceProfile& prof);

// HEATNET_CONV_ROUND7_LEGACY=1 sets every switch of the seventh round (the grad-weight tiles,
// the 64-bit stores and what needs them: 8 sums a store, transposed partials, the all-taps
// pack, the vec4 split sums), for whole-round before/after runs; the fifth round's switch sets
// it too, so that one keeps meaning the fourth round's kernels.
bool round7_legacy();

void split_k(const Tensor& out, int64_t N, int64_t chunk, int64_t splits, int64_t min_splits, const SplitFn& fn);
// split_k for out viewed as `rows` rows: where partials are used, rows % 4 == 0 and the binding
// allows, fn is told (transposed = true) to write each slice as [column][row], whole vec4s of
// rows, and reduce_splits_t sums them back into out's [row][column] layout (the same sums).
using SplitFnRows = std::function<void(int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t splits,
                                       bool transposed)>;
void split_k_rows(const Tensor& out, int64_t rows, int64_t N, int64_t chunk, int64_t splits, int64_t min_splits,
                  const SplitFnRows& fn);

// grad-bias for every path: a fixed-order reduction over n, p, q.
Tensor bias_grad(const Tensor& grad_out);

uint32_t u32(int64_t v);  // checked narrowing for push constants
uint32_t ceil_div(int64_t a, int64_t b);

// Per-path kernels (conv2d_reference.cpp, conv2d_cpu.cpp, conv2d_gpu.cpp). Outputs are
// allocated by the caller with the right shape.
void reference_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y);
void reference_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx);
void reference_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw);
void cpu_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y);
void cpu_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx);
void cpu_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw);
// The shifted-pack CpuDevice kernels (conv2d_cpu_taps.cpp): each returns false, doing
// nothing, where it does not apply (the cpu_tile / cpu_wgrad kernels run instead).
bool taps_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y);
bool taps_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx);
bool taps_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw);
void gpu_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y);
void gpu_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx);
void gpu_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw);

}  // namespace heatnet::ops::conv
