#include "ops/channel_reduce.hpp"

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
}  // namespace

Tensor channel_reduce(ChannelSum kind, const Tensor& x, const Tensor& dy, const Tensor& mean, float scale,
                      const char* op) {
  NCInner d = nc_inner(x, op);
  check_u32(x, op);
  const bool uses_dy = kind == ChannelSum::DotDev || kind == ChannelSum::PreluGrad;
  const bool uses_mean = kind == ChannelSum::SqDev || kind == ChannelSum::DotDev;
  gpu::Device& dev = device_of(x);
  gpu::Stream& s = dev.stream();
  Tensor out(dev, {static_cast<int64_t>(d.c)});
  if (d.c == 0) return out;
  if (d.n == 0 || d.inner == 0) {  // an empty sum is 0
    s.fill(out.span(), 0);
    return out;
  }
  // 256 strand sums a plane, folded per plane by channel_tree, then over n by channel_combine.
  Tensor strands(dev, {static_cast<int64_t>(d.n * d.c * 256)});
  Tensor partial(dev, {static_cast<int64_t>(d.n * d.c)});
  gpu::Kernel& k = dev.kernels().get(kernel_name(kind));
  gpu::Kernel& kt = dev.kernels().get(std::string(kernel_name(kind)) + "_texel");
  Window wm = uses_mean ? window(mean) : Window{};
  for_each_plane_chunk(dev, d.n * d.c, d.inner, op, [&](uint64_t p0, uint64_t np) {
    Window wx = window(x, p0 * d.inner, np * d.inner);
    Window wd = uses_dy ? window(dy, p0 * d.inner, np * d.inner) : Window{};
    ReducePush p{uint32_t(np), uint32_t(p0), uint32_t(d.c), uint32_t(d.inner), wx.offset, wd.offset, wm.offset};
    gpu::Groups g = s.groups_for(k, np * 256);
    const bool tx = texel_views_ok(uses_dy ? std::initializer_list<gpu::BufferSpan>{wx.span, wd.span}
                                           : std::initializer_list<gpu::BufferSpan>{wx.span}, 4);
    gpu::Kernel& kk = tx ? kt : k;
    const gpu::Arg ax = tx ? float_texels(wx.span) : gpu::Arg(wx.span), ad = tx ? float_texels(wd.span) : gpu::Arg(wd.span);
    switch (kind) {
      case ChannelSum::Sum: s.dispatch(kk, {ax, strands.span()}, p, g); break;
      case ChannelSum::SqDev: s.dispatch(kk, {ax, wm.span, strands.span()}, p, g); break;
      case ChannelSum::DotDev: s.dispatch(kk, {ax, ad, wm.span, strands.span()}, p, g); break;
      case ChannelSum::PreluGrad: s.dispatch(kk, {ax, ad, strands.span()}, p, g); break;
    }
  });
  gpu::Kernel& tree = dev.kernels().get("elementwise/channel_tree");
  s.dispatch(tree, {strands.span(), partial.span()}, uint32_t(d.n * d.c), s.groups_for(tree, d.n * d.c));
  gpu::Kernel& join = dev.kernels().get("elementwise/channel_combine");
  s.dispatch(join, {partial.span(), out.span()}, CombinePush{uint32_t(d.c), uint32_t(d.n), 0, scale},
             s.groups_for(join, d.c));
  return out;
}

}  // namespace heatnet::ops::detail
