// The CpuDevice path (lavapipe): register tiles without shared memory, operands through
// uniform texel buffers (shaders/conv2d/cpu_tile.comp, cpu_wgrad.comp). Weights are first
// reordered so a tile reads 4 output channels of one tap as one vec4.
#include <algorithm>
#include <cstdlib>
#include <string>

#include "env_switch.hpp"
#include "ops/conv2d_internal.hpp"

namespace heatnet::ops::conv {
namespace {

// HEATNET_CONV_LEGACY=1 runs only the older kernels below (cpu_tile, cpu_wgrad), so a
// benchmark can show both in one session.
bool legacy() {
  static const bool on = detail::env_switch("HEATNET_CONV_LEGACY");
  return on;
}

constexpr int64_t kTile = 8;    // output channels per invocation in cpu_wgrad (TK)
constexpr int64_t kLanes = 64;  // local_size_x of the CPU kernels
constexpr int64_t kPackCols = 16;  // packed weight rows are padded to the widest tile

// Output channels per invocation of cpu_tile (its variants _k4, _k8, _k16): more channels
// share each input fetch (16 measured fastest on the 3x3 64->64 layer), fewer waste less
// work on padding channels when there are few.
int64_t tile_channels(int64_t oc) { return oc <= 4 ? 4 : oc <= 8 ? 8 : 16; }

// pack_weights.comp: [taps + 1][cols] with the bias (or zeros) as the last row.
Tensor pack(const Geometry& g, const Tensor& w, const Tensor* bias, bool dgrad) {
  gpu::Device& dev = w.storage()->device();
  int64_t rows = (dgrad ? g.K : g.C) * g.R * g.S, ncol = dgrad ? g.C : g.K;
  int64_t cols = (ncol + kPackCols - 1) / kPackCols * kPackCols;
  Tensor packed(dev, {(rows + 1) * cols});
  gpu::Kernel& k = dev.kernels().get(dgrad ? "conv2d/pack_dgrad" : "conv2d/pack_fwd");
  Bound wb = bind(w), bb = bias ? bind(*bias) : wb, pb = bind(packed);
  ConvPush push = g.push();
  push.off0 = wb.off, push.off1 = bb.off, push.cols = u32(cols), push.has_bias = bias != nullptr;
  dev.stream().dispatch(k, {wb.span, bb.span, pb.span}, push, dev.stream().groups_for(k, uint64_t(packed.numel())));
  return packed;
}

// Forward and grad-input share one kernel: the gathered tensor `in` (x or dy) has `in_img`
// elements per image, the written `out` (y or dx) has oc channels of oh x ow.
void tile(const Geometry& g, const Tensor& in, const Tensor& w, const Tensor* bias, const Tensor& out, bool dgrad) {
  gpu::Device& dev = in.storage()->device();
  const int64_t oc = dgrad ? g.C : g.K, oh = dgrad ? g.H : g.P, ow = dgrad ? g.W : g.Q;
  const int64_t tk = tile_channels(oc);
  check_loop_trips(dev, (dgrad ? g.K : g.C) * g.R * g.S + g.R * g.S + g.R, "the cpu-device tile");
  Tensor packed = pack(g, w, bias, dgrad);
  // grad-input runs one output phase (h % sh, w % sw) per workgroup z; phase 0 is the largest.
  const int64_t sy = dgrad ? g.p.stride_h : 1, sx = dgrad ? g.p.stride_w : 1;
  const int64_t in_img = in.numel() / g.N, out_img = oc * oh * ow;
  const int64_t cells = (oh + sy - 1) / sy * (((ow + sx - 1) / sx + 3) / 4);
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(in_img, out_img), (cells + kLanes - 1) / kLanes + 1);
  Bound pb = bind(packed);
  for (int64_t n0 = 0; n0 < g.N; n0 += chunk) {
    int64_t nb = std::min(chunk, g.N - n0);
    Bound ib = bind(in, n0 * in_img, nb * in_img), ob = bind(out, n0 * out_img, nb * out_img);
    // vec4 reads need unit column steps and rows that start on a vec4.
    const int64_t gw = dgrad ? g.Q : g.W;
    const bool vec = (dgrad || g.p.stride_w == 1) && gw % 4 == 0 && ib.off % 4 == 0;
    gpu::Kernel& k = dev.kernels().get(std::string("conv2d/") + (dgrad ? "cpu_dgrad" : "cpu_fwd") + (vec ? "_v" : "") +
                                       "_k" + std::to_string(tk));
    ConvPush push = g.push();
    push.N = u32(nb), push.off0 = ib.off, push.off1 = 0, push.off2 = ob.off;
    push.cols = u32(packed.numel() / ((dgrad ? g.K : g.C) * g.R * g.S + 1));
    dev.stream().dispatch(k,
                          {gpu::texel(ib.span, vec ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R32_SFLOAT), gpu::texel(pb.span, VK_FORMAT_R32G32B32A32_SFLOAT),
                           ob.span},
                          push, {ceil_div(nb * cells, kLanes), ceil_div(oc, tk), u32(sy * sx)});
  }
}

}  // namespace

void cpu_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y) {
  if (!legacy() && taps_forward(g, x, w, bias, y)) return;
  tile(g, x, w, bias, y, false);
}

void cpu_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx) {
  if (!legacy() && taps_grad_input(g, dy, w, dx)) return;
  tile(g, dy, w, nullptr, dx, true);
}

void cpu_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw) {
  if (!legacy() && taps_grad_weight(g, dy, x, dw)) return;
  gpu::Device& dev = dy.storage()->device();
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(xi, yi), 1);
  // vec4 reads of 4 output columns need unit column stride and rows that start on a vec4
  // (chunks keep that: whole images of a multiple of 4 elements).
  const bool vec = g.p.stride_w == 1 && g.W % 4 == 0 && g.Q % 4 == 0 && bind(dy).off % 4 == 0 && bind(x).off % 4 == 0;
  gpu::Kernel& k = dev.kernels().get(vec ? "conv2d/cpu_wgrad_v" : "conv2d/cpu_wgrad");
  // Enough workgroups to keep every core busy; at least 8 output rows per split.
  const uint32_t gx = ceil_div(ceil_div(g.crs(), 4), kLanes), gy = ceil_div(g.K, kTile);
  int64_t want = (32 + gx * gy - 1) / (gx * gy), rows = std::min(chunk, g.N) * g.P;
  int64_t splits = std::clamp<int64_t>(want, 1, std::max<int64_t>(1, rows / 8));
  // Each invocation loops over split_rows rows of Q (or Q/4) columns: keep that in the limit.
  const int64_t rows_max = std::max<int64_t>(1, kMaxLoopTrips / ((vec ? g.Q / 4 : g.Q) + 2));
  const VkFormat fmt = vec ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R32_SFLOAT;
  split_k(dw, g.N, chunk, splits, (rows + rows_max - 1) / rows_max, [&](int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t sp) {
    Bound yb = bind(dy, n0 * yi, nb * yi), xb = bind(x, n0 * xi, nb * xi);
    ConvPush push = g.push();
    push.N = u32(nb), push.off0 = yb.off, push.off1 = xb.off, push.off2 = out_off;
    push.split_rows = ceil_div(nb * g.P, sp), push.splits = sp;
    dev.stream().dispatch(k, {gpu::texel(yb.span, fmt), gpu::texel(xb.span, fmt), part.span}, push, {gx, gy, sp});
  });
}

}  // namespace heatnet::ops::conv
