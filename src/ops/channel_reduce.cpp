#include "ops/channel_reduce.hpp"

#include <string>

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"
#include "ops/texel_input.hpp"

namespace heatnet::ops::detail {

namespace {
struct ReducePush {
  uint32_t planes, plane0, channels, inner, x_off, dy_off, mean_off;
};
struct CombinePush {
  uint32_t channels, samples, o_off;
  float scale;
};

const char* kernel_name(ChannelSum kind) {
  switch (kind) {
    case ChannelSum::Sum: return "elementwise/channel_sum";
    case ChannelSum::SqDev: return "elementwise/channel_sqdev";
    case ChannelSum::DotDev: return "elementwise/channel_dotdev";
    case ChannelSum::PreluGrad: return "elementwise/channel_prelu_grad";
  }
  return "";
}

bool uses_dy(ChannelSum kind) { return kind == ChannelSum::DotDev || kind == ChannelSum::PreluGrad; }
bool uses_mean(ChannelSum kind) { return kind == ChannelSum::SqDev || kind == ChannelSum::DotDev; }

// How a window of planes is read: storage buffers (r32 lanes), r32f texel views, or rgba32f
// texel views four strands a lane (channel_reduce_quad.comp: inner and the windows' offsets
// on whole vec4s).
enum class Read { Storage, Texel, Quad };

Read read_mode(uint64_t inner, const Window& wx, const Window* wd) {
  const bool quad_shape = !texel_round6_legacy() && inner % 4 == 0 && wx.offset % 4 == 0 && (!wd || wd->offset % 4 == 0);
  if (quad_shape && (wd ? texel_views_ok({wx.span, wd->span}, 16) : texel_views_ok({wx.span}, 16))) return Read::Quad;
  if (wd ? texel_views_ok({wx.span, wd->span}, 4) : texel_views_ok({wx.span}, 4)) return Read::Texel;
  return Read::Storage;
}

gpu::Arg input(Read r, const Window& w) {
  if (r == Read::Quad) return vec4_texels(w.span);
  if (r == Read::Texel) return float_texels(w.span);
  return w.span;
}

// The planes' 256 strand sums folded per plane (channel_tree), then joined over n
// (channel_combine) into a [C] tensor, times scale.
Tensor fold_strands(gpu::Device& dev, const Tensor& strands, NCInner d, float scale) {
  gpu::Stream& s = dev.stream();
  Tensor partial(dev, {static_cast<int64_t>(d.n * d.c)}), out(dev, {static_cast<int64_t>(d.c)});
  gpu::Kernel& tree = dev.kernels().get("elementwise/channel_tree");
  s.dispatch(tree, {strands.span(), partial.span()}, uint32_t(d.n * d.c), s.groups_for(tree, d.n * d.c));
  gpu::Kernel& join = dev.kernels().get("elementwise/channel_combine");
  s.dispatch(join, {partial.span(), out.span()}, CombinePush{uint32_t(d.c), uint32_t(d.n), 0, scale},
             s.groups_for(join, d.c));
  return out;
}

// An empty sum is 0; returns false when there is nothing to reduce.
bool nonempty(gpu::Device& dev, NCInner d, const Tensor& out) {
  if (d.c == 0) return false;
  if (d.n == 0 || d.inner == 0) {
    dev.stream().fill(out.span(), 0);
    return false;
  }
  return true;
}
}  // namespace

Tensor channel_reduce(ChannelSum kind, const Tensor& x, const Tensor& dy, const Tensor& mean, float scale,
                      const char* op) {
  NCInner d = nc_inner(x, op);
  check_u32(x, op);
  gpu::Device& dev = device_of(x);
  gpu::Stream& s = dev.stream();
  Tensor out(dev, {static_cast<int64_t>(d.c)});
  if (!nonempty(dev, d, out)) return out;
  // 256 strand sums a plane, folded per plane by channel_tree, then over n by channel_combine.
  Tensor strands(dev, {static_cast<int64_t>(d.n * d.c * 256)});
  const std::string name = kernel_name(kind);
  Window wm = uses_mean(kind) ? window(mean) : Window{};
  for_each_plane_chunk(dev, d.n * d.c, d.inner, op, [&](uint64_t p0, uint64_t np) {
    Window wx = window(x, p0 * d.inner, np * d.inner);
    Window wd = uses_dy(kind) ? window(dy, p0 * d.inner, np * d.inner) : Window{};
    ReducePush p{uint32_t(np), uint32_t(p0), uint32_t(d.c), uint32_t(d.inner), wx.offset, wd.offset, wm.offset};
    const Read r = read_mode(d.inner, wx, uses_dy(kind) ? &wd : nullptr);
    gpu::Kernel& k = dev.kernels().get(r == Read::Quad ? name + "_quad" : r == Read::Texel ? name + "_texel" : name);
    gpu::Groups g = s.groups_for(k, np * (r == Read::Quad ? 64 : 256));
    const gpu::Arg ax = input(r, wx), ad = input(r, wd);
    switch (kind) {
      case ChannelSum::Sum: s.dispatch(k, {ax, strands.span()}, p, g); break;
      case ChannelSum::SqDev: s.dispatch(k, {ax, wm.span, strands.span()}, p, g); break;
      case ChannelSum::DotDev: s.dispatch(k, {ax, ad, wm.span, strands.span()}, p, g); break;
      case ChannelSum::PreluGrad: s.dispatch(k, {ax, ad, strands.span()}, p, g); break;
    }
  });
  return fold_strands(dev, strands, d, scale);
}

ChannelSums channel_sum_and_dotdev(const Tensor& x, const Tensor& dy, const Tensor& mean, const char* op) {
  NCInner d = nc_inner(x, op);
  check_u32(x, op);
  gpu::Device& dev = device_of(x);
  gpu::Stream& s = dev.stream();
  ChannelSums out{Tensor(dev, {static_cast<int64_t>(d.c)}), Tensor(dev, {static_cast<int64_t>(d.c)})};
  const bool any_dy = nonempty(dev, d, out.sum_dy), any_dot = nonempty(dev, d, out.sum_dot);
  if (!any_dy || !any_dot) return out;
  Tensor strands_dy(dev, {static_cast<int64_t>(d.n * d.c * 256)}), strands_dot(dev, {static_cast<int64_t>(d.n * d.c * 256)});
  gpu::Kernel& k = dev.kernels().get("elementwise/channel_sum_dotdev_quad");
  Window wm = window(mean);
  bool fused = true;
  for_each_plane_chunk(dev, d.n * d.c, d.inner, op, [&](uint64_t p0, uint64_t np) {
    Window wx = window(x, p0 * d.inner, np * d.inner), wd = window(dy, p0 * d.inner, np * d.inner);
    fused = fused && read_mode(d.inner, wx, &wd) == Read::Quad;
  });
  if (!fused)
    return {channel_reduce(ChannelSum::Sum, dy, {}, {}, 1.0f, op), channel_reduce(ChannelSum::DotDev, x, dy, mean, 1.0f, op)};
  for_each_plane_chunk(dev, d.n * d.c, d.inner, op, [&](uint64_t p0, uint64_t np) {
    Window wx = window(x, p0 * d.inner, np * d.inner), wd = window(dy, p0 * d.inner, np * d.inner);
    ReducePush p{uint32_t(np), uint32_t(p0), uint32_t(d.c), uint32_t(d.inner), wx.offset, wd.offset, wm.offset};
    s.dispatch(k, {vec4_texels(wx.span), vec4_texels(wd.span), wm.span, strands_dot.span(), strands_dy.span()}, p,
               s.groups_for(k, np * 64));
  });
  return {fold_strands(dev, strands_dy, d, 1.0f), fold_strands(dev, strands_dot, d, 1.0f)};
}

}  // namespace heatnet::ops::detail
