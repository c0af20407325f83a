// The Gpu path: one shared-memory tiled implicit GEMM (shaders/conv2d/gpu_gemm.comp) in
// three variants. 64x64 output blocks; grad-weight splits the pixel reduction over
// workgroup z so small K x CRS problems still fill the device.
#include <algorithm>

#include "ops/conv2d_internal.hpp"

namespace heatnet::ops::conv {
namespace {
constexpr int64_t kBlock = 64;  // BM = BN in the shader

// Row blocks along x, continuing in z past the group-count limit (the shader folds them).
gpu::Groups row_blocks(const gpu::Device& dev, int64_t rows, int64_t cols) {
  int64_t blocks = (rows + kBlock - 1) / kBlock, x = std::min<int64_t>(blocks, dev.profile().max_workgroup_count[0]);
  return {u32(x), ceil_div(cols, kBlock), ceil_div(blocks, x)};
}
}  // namespace

void gpu_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y) {
  gpu::Device& dev = x.storage()->device();
  gpu::Kernel& k = dev.kernels().get("conv2d/gpu_fwd");
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(xi, yi), 1);
  check_loop_trips(dev, g.crs() / 16 + 2, "the gpu forward");
  Bound wb = bind(w), bb = bias ? bind(*bias) : wb;
  for (int64_t n0 = 0; n0 < g.N; n0 += chunk) {
    int64_t nb = std::min(chunk, g.N - n0);
    Bound xb = bind(x, n0 * xi, nb * xi), ob = bind(y, n0 * yi, nb * yi);
    ConvPush push = g.push();
    push.N = u32(nb), push.off0 = xb.off, push.off1 = wb.off, push.off2 = bb.off, push.off3 = ob.off;
    push.has_bias = bias != nullptr;
    dev.stream().dispatch(k, {xb.span, wb.span, bb.span, ob.span}, push,
                          row_blocks(dev, nb * g.P * g.Q, g.K));
  }
}

void gpu_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx) {
  gpu::Device& dev = dy.storage()->device();
  gpu::Kernel& k = dev.kernels().get("conv2d/gpu_dgrad");
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(xi, yi), 1);
  check_loop_trips(dev, g.K * g.R * g.S / 16 + 2, "the gpu grad-input");
  Bound wb = bind(w);
  for (int64_t n0 = 0; n0 < g.N; n0 += chunk) {
    int64_t nb = std::min(chunk, g.N - n0);
    Bound yb = bind(dy, n0 * yi, nb * yi), ob = bind(dx, n0 * xi, nb * xi);
    ConvPush push = g.push();
    push.N = u32(nb), push.off0 = yb.off, push.off1 = wb.off, push.off3 = ob.off;
    // Binding 2 (bias) is unused in this variant; any valid range satisfies the layout.
    dev.stream().dispatch(k, {yb.span, wb.span, wb.span, ob.span}, push,
                          row_blocks(dev, nb * g.H * g.W, g.C));
  }
}

void gpu_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw) {
  gpu::Device& dev = dy.storage()->device();
  gpu::Kernel& k = dev.kernels().get("conv2d/gpu_wgrad");
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(xi, yi), 1);
  const uint32_t gx = ceil_div(g.K, kBlock), gy = ceil_div(g.crs(), kBlock);
  // About 256 workgroups in all, each reducing at least 256 pixels.
  int64_t pixels = std::min(chunk, g.N) * g.P * g.Q, want = (256 + gx * gy - 1) / (gx * gy);
  int64_t splits = std::clamp<int64_t>(want, 1, std::max<int64_t>(1, pixels / 256));
  const int64_t pixels_max = kMaxLoopTrips * 16;  // the k loop steps 16 pixels
  split_k(dw, g.N, chunk, splits, (pixels + pixels_max - 1) / pixels_max, [&](int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t sp) {
    Bound yb = bind(dy, n0 * yi, nb * yi), xb = bind(x, n0 * xi, nb * xi);
    ConvPush push = g.push();
    push.N = u32(nb), push.off0 = yb.off, push.off1 = xb.off, push.off3 = out_off;
    // Pixels per split, a multiple of the shader's 16-deep k tile.
    push.split_rows = ceil_div(ceil_div(nb * g.P * g.Q, sp), 16) * 16, push.splits = sp;
    dev.stream().dispatch(k, {yb.span, xb.span, xb.span, part.span}, push, {gx, gy, sp});
  });
}

}  // namespace heatnet::ops::conv
