// Helpers every conv2d path uses: geometry, aligned bindings, batch chunks, the split-K
// reduction and grad-bias.
#include <algorithm>
#include <limits>
#include <string>

#include "heatnet/error.hpp"
#include "ops/conv2d_internal.hpp"

namespace heatnet::ops::conv {

uint32_t u32(int64_t v) {
  if (v < 0 || v > int64_t(std::numeric_limits<uint32_t>::max()))
    throw InputError("conv2d: size " + std::to_string(v) + " does not fit the kernels' 32-bit indices");
  return static_cast<uint32_t>(v);
}

uint32_t ceil_div(int64_t a, int64_t b) { return u32((a + b - 1) / b); }

Geometry geometry(const Shape& x, const Shape& w, const Conv2dParams& p) {
  Geometry g{x[0], x[1], x[2], x[3], w[0], w[2], w[3], 0, 0, p};
  g.P = conv2d_out_size(g.H, g.R, p.stride_h, p.pad_h, p.dilation_h);
  g.Q = conv2d_out_size(g.W, g.S, p.stride_w, p.pad_w, p.dilation_w);
  // Every flat index a kernel forms must fit 32 bits (the largest tensor is checked here;
  // bindings are further limited per chunk).
  u32(std::max({g.N * g.C * g.H * g.W, g.N * g.K * g.P * g.Q, g.K * g.crs()}));
  return g;
}

ConvPush Geometry::push() const {
  ConvPush c{};
  c.N = u32(N), c.C = u32(C), c.H = u32(H), c.W = u32(W);
  c.K = u32(K), c.P = u32(P), c.Q = u32(Q), c.R = u32(R), c.S = u32(S);
  c.sh = p.stride_h, c.sw = p.stride_w, c.ph = p.pad_h, c.pw = p.pad_w, c.dh = p.dilation_h, c.dw = p.dilation_w;
  return c;
}

Bound bind(const Tensor& t, int64_t first, int64_t count) {
  if (count < 0) count = t.numel() - first;
  const auto& prof = t.storage()->device().profile();
  uint64_t align = std::max<uint64_t>({prof.storage_offset_alignment, prof.texel_offset_alignment, 16});
  uint64_t begin = t.offset() + uint64_t(first) * 4;               // bytes into the Buffer
  uint64_t slack = (t.storage()->offset() + begin) % align;        // the block's offset counts
  Bound b;
  b.span = gpu::BufferSpan(*t.storage(), begin - slack, slack + uint64_t(std::max<int64_t>(count, 1)) * 4);
  // Texel ranges must be whole vec4s for RGBA32F views: round up inside the Buffer.
  uint64_t padded = (b.span.bytes + 15) / 16 * 16;
  if (b.span.offset + padded <= t.storage()->size()) b.span.bytes = padded;
  b.off = u32(int64_t(slack / 4));
  return b;
}

int64_t batch_chunk(const gpu::DeviceProfile& prof, int64_t N, int64_t per_image_elems, int64_t per_image_groups) {
  // Leave room for the alignment slack a binding may start with.
  uint64_t max_elems = std::min<uint64_t>(prof.max_storage_range / 4, prof.max_texel_elements) - 1024;
  int64_t by_size = int64_t(max_elems) / std::max<int64_t>(per_image_elems, 1);
  int64_t by_groups = int64_t(prof.max_workgroup_count[0]) / std::max<int64_t>(per_image_groups, 1);
  int64_t nb = std::min({N, by_size, by_groups});
  if (nb < 1)
    throw InputError("conv2d: one image (" + std::to_string(per_image_elems) +
                     " elements) is larger than one device binding or dispatch allows");
  return nb;
}

void split_k(const Geometry& g, const Tensor& dw, int64_t chunk, uint32_t splits, const SplitFn& fn) {
  const auto& prof = dw.storage()->device().profile();
  int64_t chunks = (g.N + chunk - 1) / chunk, slice = g.K * g.crs();
  int64_t room = int64_t(std::min<uint64_t>(prof.max_storage_range / 4, prof.max_texel_elements) - 1024);
  int64_t most = std::max<int64_t>(1, room / (slice * chunks));
  splits = u32(std::clamp<int64_t>(splits, 1, most));
  if (chunks * splits == 1) {
    Bound b = bind(dw);
    fn(0, g.N, b, b.off, 1);
    return;
  }
  if (chunks * splits * slice > room) throw InputError("conv2d: grad-weight partials exceed one device binding");
  Tensor part(dw.storage()->device(), {chunks * splits, g.K, g.C, g.R, g.S});
  Bound pb = bind(part);
  for (int64_t c = 0; c < chunks; ++c) {
    int64_t n0 = c * chunk, nb = std::min(chunk, g.N - n0);
    fn(n0, nb, pb, pb.off + u32(c * splits * slice), splits);
  }
  gpu::Stream& stream = dw.storage()->device().stream();
  gpu::Kernel& k = dw.storage()->device().kernels().get("conv2d/reduce_splits");
  ConvPush push{};
  Bound ob = bind(dw);
  push.off0 = pb.off, push.off1 = ob.off, push.splits = u32(chunks * splits), push.count = u32(slice);
  stream.dispatch(k, {pb.span, ob.span}, push, stream.groups_for(k, uint64_t(slice)));
}

Tensor bias_grad(const Tensor& dy) {
  gpu::Device& dev = dy.storage()->device();
  const int64_t N = dy.dim(0), K = dy.dim(1), P = dy.dim(2), Q = dy.dim(3);
  Tensor db(dev, {K});
  gpu::Kernel& k = dev.kernels().get("conv2d/bias_grad");
  int64_t chunk = batch_chunk(dev.profile(), N, K * P * Q, 1);
  Bound ob = bind(db);
  for (int64_t n0 = 0; n0 < N; n0 += chunk) {
    int64_t nb = std::min(chunk, N - n0);
    Bound ib = bind(dy, n0 * K * P * Q, nb * K * P * Q);
    ConvPush push{};
    push.N = u32(nb), push.K = u32(K), push.P = u32(P), push.Q = u32(Q);
    push.off0 = ib.off, push.off1 = ob.off, push.has_bias = n0 > 0;  // later chunks add on
    dev.stream().dispatch(k, {ib.span, ob.span}, push, {u32(K), 1, 1});
  }
  return db;
}

}  // namespace heatnet::ops::conv
