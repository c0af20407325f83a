// The Reference path: one output element per invocation (shaders/conv2d/ref_*.comp). Slow
// and simple on purpose: the tiled paths are checked against it and the CPU reference.
#include <algorithm>

#include "ops/conv2d_internal.hpp"

namespace heatnet::ops::conv {

void reference_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y) {
  gpu::Device& dev = x.storage()->device();
  gpu::Kernel& k = dev.kernels().get("conv2d/ref_fwd");
  check_loop_trips(dev, g.crs() + g.C * g.R + g.C, "the reference forward");
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(xi, yi), 1);
  Bound wb = bind(w), bb = bias ? bind(*bias) : wb;
  for (int64_t n0 = 0; n0 < g.N; n0 += chunk) {
    int64_t nb = std::min(chunk, g.N - n0);
    Bound xb = bind(x, n0 * xi, nb * xi), ob = bind(y, n0 * yi, nb * yi);
    ConvPush push = g.push();
    push.N = u32(nb), push.off0 = xb.off, push.off1 = wb.off, push.off2 = bb.off, push.off3 = ob.off;
    push.has_bias = bias != nullptr;
    dev.stream().dispatch(k, {xb.span, wb.span, bb.span, ob.span}, push, dev.stream().groups_for(k, uint64_t(nb * yi)));
  }
}

void reference_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx) {
  gpu::Device& dev = dy.storage()->device();
  gpu::Kernel& k = dev.kernels().get("conv2d/ref_dgrad");
  check_loop_trips(dev, g.K * g.R * g.S + g.K * g.R + g.K, "the reference grad-input");
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(xi, yi), 1);
  Bound wb = bind(w);
  for (int64_t n0 = 0; n0 < g.N; n0 += chunk) {
    int64_t nb = std::min(chunk, g.N - n0);
    Bound yb = bind(dy, n0 * yi, nb * yi), ob = bind(dx, n0 * xi, nb * xi);
    ConvPush push = g.push();
    push.N = u32(nb), push.off0 = yb.off, push.off1 = wb.off, push.off2 = ob.off;
    dev.stream().dispatch(k, {yb.span, wb.span, ob.span}, push, dev.stream().groups_for(k, uint64_t(nb * xi)));
  }
}

void reference_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw) {
  gpu::Device& dev = dy.storage()->device();
  gpu::Kernel& k = dev.kernels().get("conv2d/ref_wgrad");
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  int64_t chunk = batch_chunk(dev.profile(), g.N, std::max(xi, yi), 1);
  // As few splits as the loop-trip limit allows: each invocation walks split_rows rows of Q.
  const int64_t rows = std::min(chunk, g.N) * g.P, rows_max = std::max<int64_t>(1, kMaxLoopTrips / (g.Q + 2));
  split_k(dw, g.N, chunk, 1, (rows + rows_max - 1) / rows_max,
          [&](int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t sp) {
            Bound yb = bind(dy, n0 * yi, nb * yi), xb = bind(x, n0 * xi, nb * xi);
            ConvPush push = g.push();
            push.N = u32(nb), push.off0 = yb.off, push.off1 = xb.off, push.off2 = out_off;
            push.split_rows = ceil_div(nb * g.P, sp);
            gpu::Groups groups = dev.stream().groups_for(k, uint64_t(g.K * g.crs()));
            groups.z = sp;
            dev.stream().dispatch(k, {yb.span, xb.span, part.span}, push, groups);
          });
}

}  // namespace heatnet::ops::conv
