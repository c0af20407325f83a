#include "ops/channel_reduce.hpp"

#include <algorithm>

#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include "ops/chunked_dispatch.hpp"
#include "ops/op_checks.hpp"

namespace heatnet::ops::detail {

namespace {
constexpr uint64_t kMaxLoopTrips = 32768;  // per invocation: llvmpipe ends longer loops silently

struct ReducePush {
  uint32_t planes, plane0, channels, inner, x_off, dy_off, mean_off, segments;
};
struct CombinePush {
  uint32_t channels, samples, segments, o_off;
  float scale;
};

// Strands per plane: about 256 positions each (enough invocations for lavapipe's threads and
// a GPU's lanes), within the per-invocation loop limit in both passes.
uint32_t segments_for(uint64_t n, uint64_t inner, const char* op) {
  uint64_t s = std::clamp<uint64_t>((inner + 255) / 256, 1, std::max<uint64_t>(1, kMaxLoopTrips / n));
  if ((inner + s - 1) / s > kMaxLoopTrips || n * s > kMaxLoopTrips)
    throw Error(std::string(op) + ": " + std::to_string(n) + " samples of " + std::to_string(inner) +
                " positions are more than one reduction can sum within the loop limit");
  return uint32_t(s);
}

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
  // Four floats a strand position where x (and dy) hold whole, aligned vec4s per plane.
  const uint32_t lanes = vec4_ready({&x, uses_dy ? &dy : &x}, d.inner) ? 4 : 1;
  const uint64_t inner = d.inner / lanes;
  const uint32_t segments = segments_for(d.n, inner, op);
  Tensor partial(dev, {static_cast<int64_t>(d.n * d.c * segments)});
  gpu::Kernel& k = dev.kernels().get(std::string(kernel_name(kind)) + (lanes == 4 ? "_vec4" : ""));
  Window wm = uses_mean ? window(mean) : Window{};
  for_each_plane_chunk(dev, d.n * d.c, d.inner, op, [&](uint64_t p0, uint64_t np) {
    Window wx = window(x, p0 * d.inner, np * d.inner);
    Window wd = uses_dy ? window(dy, p0 * d.inner, np * d.inner) : Window{};
    ReducePush p{uint32_t(np), uint32_t(p0), uint32_t(d.c), uint32_t(inner), wx.offset / lanes, wd.offset / lanes,
                 wm.offset, segments};
    gpu::Groups g = s.groups_for(k, np * segments);
    switch (kind) {
      case ChannelSum::Sum: s.dispatch(k, {wx.span, partial.span()}, p, g); break;
      case ChannelSum::SqDev: s.dispatch(k, {wx.span, wm.span, partial.span()}, p, g); break;
      case ChannelSum::DotDev: s.dispatch(k, {wx.span, wd.span, wm.span, partial.span()}, p, g); break;
      case ChannelSum::PreluGrad: s.dispatch(k, {wx.span, wd.span, partial.span()}, p, g); break;
    }
  });
  gpu::Kernel& join = dev.kernels().get("elementwise/channel_combine");
  s.dispatch(join, {partial.span(), out.span()}, CombinePush{uint32_t(d.c), uint32_t(d.n), segments, 0, scale},
             s.groups_for(join, d.c));
  return out;
}

}  // namespace heatnet::ops::detail
