// Helpers every conv2d path uses: geometry, aligned bindings, batch chunks, the split-K
// reduction and grad-bias.
#include <algorithm>
#include <limits>
#include <string>

#include "heatnet/error.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/conv2d_internal.hpp"
#include "ops/env_switch.hpp"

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

int64_t binding_elements(const gpu::DeviceProfile& prof) {
  uint64_t e = std::min<uint64_t>(prof.max_storage_range / 4, prof.max_texel_elements);
  if (detail::chunk_override()) e = std::min<uint64_t>(e, detail::chunk_override());
  return int64_t(e) - 1024;
}

int64_t batch_chunk(const gpu::DeviceProfile& prof, int64_t N, int64_t per_image_elems, int64_t per_image_groups) {
  int64_t by_size = binding_elements(prof) / std::max<int64_t>(per_image_elems, 1);
  int64_t by_groups = int64_t(prof.max_workgroup_count[0]) / std::max<int64_t>(per_image_groups, 1);
  int64_t nb = std::min({N, by_size, by_groups});
  if (nb < 1)
    throw InputError("conv2d: one image (" + std::to_string(per_image_elems) +
                     " elements) is larger than one device binding or dispatch allows");
  return nb;
}

void check_loop_trips(const gpu::Device& dev, int64_t trips, const char* what) {
  if (dev.profile().is_cpu && trips > kMaxLoopTrips)
    throw InputError(std::string("conv2d: ") + what + " needs " + std::to_string(trips) +
                     " loop iterations per invocation; this CPU device stops loops after 65535");
}

void split_k(const Tensor& out, int64_t N, int64_t chunk, int64_t splits, int64_t min_splits, const SplitFn& fn) {
  split_k_rows(out, 0, N, chunk, splits, min_splits,
               [&](int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t sp, bool) {
                 fn(n0, nb, part, out_off, sp);
               });
}

void split_k_rows(const Tensor& out, int64_t rows, int64_t N, int64_t chunk, int64_t splits, int64_t min_splits,
                  const SplitFnRows& fn) {
  gpu::Device& dev = out.storage()->device();
  const auto& prof = dev.profile();
  int64_t chunks = (N + chunk - 1) / chunk, slice = out.numel();
  const int64_t room = binding_elements(prof);
  if (min_splits * slice > room) throw InputError("conv2d: reduction partials would exceed one device binding");
  splits = std::clamp<int64_t>(std::max(splits, min_splits), 1, std::max(min_splits, room / (slice * chunks)));
  if (chunks * splits == 1) {
    Bound b = bind(out);
    fn(0, N, b, b.off, 1, false);
    return;
  }
  // The partials of `held` chunks fit one binding; more chunks (a large batch of large
  // images with large weights, e.g. heatnet-r50's PSP bottleneck at batch 8) go in groups,
  // each group's sum added to the previous ones in order.
  const int64_t held = std::min(chunks, std::max<int64_t>(1, room / (slice * splits)));
  Tensor part(dev, {held * splits, slice});
  Bound pb = bind(part), ob = bind(out);
  // Transposed slices ([column][row], rows % 4 == 0) summed by reduce_splits_t, a vec4 of rows a
  // lane: the same sums in the same order as the other kernels.
  const bool transposed = rows > 0 && rows % 4 == 0 && slice % rows == 0 && pb.off % 4 == 0;
  for (int64_t g0 = 0; g0 < chunks; g0 += held) {
    const int64_t gc = std::min(held, chunks - g0);
    for (int64_t c = g0; c < g0 + gc; ++c) {
      int64_t n0 = c * chunk, nb = std::min(chunk, N - n0);
      fn(n0, nb, pb, pb.off + u32((c - g0) * splits * slice), u32(splits), transposed);
    }
    check_loop_trips(dev, gc * splits, "the split reduction");
    ConvPush push{};
    push.off0 = pb.off, push.off1 = ob.off, push.splits = u32(gc * splits), push.count = u32(slice);
    if (transposed) {
      push.K = u32(rows), push.cols = u32(slice / rows);
      gpu::Kernel& k = dev.kernels().get(g0 == 0 ? "conv2d/reduce_splits_t" : "conv2d/reduce_splits_t_add");
      dev.stream().dispatch(k, {gpu::texel(pb.span, VK_FORMAT_R32G32B32A32_SFLOAT), ob.span}, push,
                            dev.stream().groups_for(k, uint64_t(slice / 4)));
      continue;
    }
    // A vec4 a lane where the slices are whole vec4s (the same sums in the same order: the
    // same bits); HEATNET_CONV_RSPLIT_LEGACY=1 (or the whole seventh round's switch, or the
    // fifth's) brings back the float kernel.
    const bool vec = slice % 4 == 0 && pb.off % 4 == 0 && ob.off % 4 == 0 &&
                     !detail::env_switch("HEATNET_CONV_RSPLIT_LEGACY") && !round7_legacy();
    if (vec) {
      gpu::Kernel& k = dev.kernels().get(g0 == 0 ? "conv2d/reduce_splits_vec" : "conv2d/reduce_splits_vec_add");
      dev.stream().dispatch(k, {gpu::texel(pb.span, VK_FORMAT_R32G32B32A32_SFLOAT), ob.span}, push,
                            dev.stream().groups_for(k, uint64_t(slice / 4)));
    } else {
      gpu::Kernel& k = dev.kernels().get(g0 == 0 ? "conv2d/reduce_splits" : "conv2d/reduce_splits_add");
      dev.stream().dispatch(k, {pb.span, ob.span}, push, dev.stream().groups_for(k, uint64_t(slice)));
    }
  }
}

Tensor bias_grad(const Tensor& dy) {
  gpu::Device& dev = dy.storage()->device();
  const int64_t N = dy.dim(0), K = dy.dim(1), P = dy.dim(2), Q = dy.dim(3);
  Tensor db(dev, {K});
  gpu::Kernel& k = dev.kernels().get("conv2d/bias_grad");
  int64_t chunk = batch_chunk(dev.profile(), N, K * P * Q, 1);
  // Workgroup z sums `span` consecutive (n, p, q) of each channel, each lane every 64th.
  const int64_t per_chunk = std::min(chunk, N) * P * Q, span_max = kMaxLoopTrips * 64;
  int64_t min_splits = (per_chunk + span_max - 1) / span_max;
  split_k(db, N, chunk, 1, min_splits, [&](int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t sp) {
    Bound ib = bind(dy, n0 * K * P * Q, nb * K * P * Q);
    ConvPush push{};
    push.N = u32(nb), push.K = u32(K), push.P = u32(P), push.Q = u32(Q);
    push.off0 = ib.off, push.off1 = out_off, push.split_rows = ceil_div(nb * P * Q, sp);
    dev.stream().dispatch(k, {ib.span, part.span}, push, {u32(K), 1, sp});
  });
  return db;
}

}  // namespace heatnet::ops::conv
