#include "ops/channel_reduce.hpp"

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"

namespace heatnet::ops::detail {

namespace {
struct ReducePush {
  uint32_t channels, inner, x_off, dy_off, mean_off, o_off;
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
  const auto& limits = dev.profile().max_workgroup_count;
  if (d.c > limits[0] || d.n > limits[1])
    fail(op, "shape " + shape_string(x.shape()) + " needs more workgroups than the device allows");
  const uint64_t sample = d.c * d.inner;
  const uint64_t per = samples_per_chunk(dev, sample * 4, op);
  Tensor partial(dev, {static_cast<int64_t>(d.n * d.c)});
  gpu::Kernel& k = dev.kernels().get(kernel_name(kind));
  Window wm = uses_mean ? window(mean) : Window{};
  for (uint64_t n0 = 0; n0 < d.n; n0 += per) {
    uint64_t nn = std::min(per, d.n - n0);
    Window wx = window(x, n0 * sample, nn * sample);
    Window wd = uses_dy ? window(dy, n0 * sample, nn * sample) : Window{};
    ReducePush p{uint32_t(d.c), uint32_t(d.inner), wx.offset, wd.offset, wm.offset, uint32_t(n0 * d.c)};
    gpu::Groups g{uint32_t(d.c), uint32_t(nn), 1};
    switch (kind) {
      case ChannelSum::Sum: s.dispatch(k, {wx.span, partial.span()}, p, g); break;
      case ChannelSum::SqDev: s.dispatch(k, {wx.span, wm.span, partial.span()}, p, g); break;
      case ChannelSum::DotDev: s.dispatch(k, {wx.span, wd.span, wm.span, partial.span()}, p, g); break;
      case ChannelSum::PreluGrad: s.dispatch(k, {wx.span, wd.span, partial.span()}, p, g); break;
    }
  }
  gpu::Kernel& join = dev.kernels().get("elementwise/channel_combine");
  s.dispatch(join, {partial.span(), out.span()}, CombinePush{uint32_t(d.c), uint32_t(d.n), 0, scale},
             s.groups_for(join, d.c));
  return out;
}

}  // namespace heatnet::ops::detail
