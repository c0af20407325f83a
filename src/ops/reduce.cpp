#include "heatnet/ops/reduce.hpp"

#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include "launch.hpp"
#include "env_switch.hpp"
#include "texel_input.hpp"

namespace heatnet::ops {
namespace {

constexpr uint64_t kFlatPerGroup = 256 * 8;  // elements a group folds (reduce_flat_strands.comp)
constexpr uint64_t kStrandGroups = 4;         // groups a lane's strand covers (its -DGROUPS)

struct FlatPush {
  uint32_t count, square;
  float scale;
};
struct BatchPush {
  uint32_t inner, batch, accumulate, square;
  float scale;
};

Tensor reduce_batch(const Tensor& x, bool square, bool mean, const char* op) {
  detail::check_dtype(x, DType::F32, op, "input");
  detail::require(x.rank() >= 1, op, "input must have a batch dimension, got " + shape_string(x.shape()));
  Shape out_shape(x.shape().begin() + 1, x.shape().end());
  int64_t batch = x.dim(0), inner = shape_numel(out_shape);
  Tensor out(detail::device_of(x), out_shape);
  double scale = mean ? 1.0 / double(batch) : 1.0;
  if (batch == 0) {
    detail::stream_of(x).fill(out.span(), std::bit_cast<uint32_t>(float(0.0 * scale)));
    return out;
  }
  // Later pieces continue each running sum in dst, so the order (and the bits) match one pass.
  detail::for_pieces(batch, detail::batch_rows(op, {&x}), [&](int64_t b, int64_t e) {
    BatchPush push{detail::u32(inner), detail::u32(e - b), b > 0, square, e == batch ? float(scale) : 1.0f};
    detail::launch(x, "reduce/batch", {x.slice_rows(b, e).span(), out.span()}, push, uint64_t(inner));
  });
  return out;
}

}  // namespace

namespace detail {
Tensor reduce_flat(const Tensor& x, bool square, double scale) {
  check_dtype(x, DType::F32, "reduce", "input");
  gpu::Device& dev = device_of(x);
  uint64_t n = uint64_t(x.numel());
  if (n == 0) {
    Tensor out(dev, {1});
    stream_of(x).fill(out.span(), std::bit_cast<uint32_t>(float(0.0 * scale)));
    return out;
  }
  // HEATNET_REDUCE_LEGACY=1: a group's strands a workgroup (benchmarks, tests; read on every call).
  const bool legacy = detail::env_switch("HEATNET_REDUCE_LEGACY");
  Tensor cur = x;
  bool first = true;
  for (;;) {
    uint64_t groups = (n + kFlatPerGroup - 1) / kFlatPerGroup;
    bool last = groups == 1;
    Tensor out(dev, {int64_t(groups)}), part(dev, {int64_t(groups) * 256});  // part: 256 strands a group
    // Pieces are whole groups (chunk_elements is a multiple of kFlatPerGroup), so the tree and
    // its bits are the same however the first level is split.
    for_pieces(int64_t(n), chunk_elements(x), [&](int64_t b, int64_t e) {
      int64_t g0 = b / int64_t(kFlatPerGroup), g1 = (e + int64_t(kFlatPerGroup) - 1) / int64_t(kFlatPerGroup);
      FlatPush push{u32(e - b), first && square, last ? float(scale) : 1.0f};
      gpu::BufferSpan src = flat_range(cur, b, e).span(), strands = part.slice_rows(g0 * 256, g1 * 256).span();
      const uint64_t full = uint64_t(e - b) / kFlatPerGroup;  // whole groups; at most one partial after them
      // The -DGROUPS and tail kernels read the source through an r32f texel view where it allows one.
      const bool texel = !legacy && texel_views_ok({src}, 4);
      const gpu::Arg in = texel ? float_texels(src) : gpu::Arg(src);
      // Sixth round: four strands a lane from an rgba32f view where the whole window takes one.
      const bool quad = texel && !texel_round6_legacy() && uint64_t(e - b) % 4 == 0 && texel_views_ok({src}, 16);
      if (full && legacy)
        launch(x, "reduce/flat_strands", {src, strands}, push, full * 256);
      else if (full && quad)
        launch(x, "reduce/flat_strands_quad", {vec4_texels(src), strands}, push, full * 64);
      else if (full)
        launch(x, texel ? "reduce/flat_strands_g4_texel" : "reduce/flat_strands_g4", {in, strands}, push,
               (full + kStrandGroups - 1) / kStrandGroups * 256);
      if (uint64_t(e - b) % kFlatPerGroup)
        launch(x, texel ? "reduce/flat_strands_tail_texel" : "reduce/flat_strands_tail",
               {in, part.slice_rows((g0 + int64_t(full)) * 256, g1 * 256).span()}, push, 256);
      push.count = u32(g1 - g0);
      launch(x, "reduce/flat_tree", {strands, out.slice_rows(g0, g1).span()}, push, uint64_t(g1 - g0));
    });
    cur = out;
    n = groups;
    first = false;
    if (last) return cur;
  }
}

Tensor reduce_flat_from_strands(const Tensor& part, uint64_t groups) {
  Tensor out(device_of(part), {int64_t(groups)});
  // reduce_flat's first level after its strands (scale 1), then its later levels over `out`.
  launch(part, "reduce/flat_tree", {part.span(), out.span()}, FlatPush{u32(int64_t(groups)), 0, 1.0f}, groups);
  return groups == 1 ? out : reduce_flat(out, false, 1.0);
}
}  // namespace detail

using detail::binding_aligned;

Tensor sum(const Tensor& x) { return detail::reduce_flat(binding_aligned(x), false, 1.0); }
Tensor sum_squares(const Tensor& x) { return detail::reduce_flat(binding_aligned(x), true, 1.0); }
Tensor mean(const Tensor& x) {
  double n = double(x.numel());
  return detail::reduce_flat(binding_aligned(x), false, n > 0 ? 1.0 / n : std::numeric_limits<double>::quiet_NaN());
}

Tensor sum_batch(const Tensor& x) { return reduce_batch(binding_aligned(x), false, false, "sum_batch"); }
Tensor mean_batch(const Tensor& x) { return reduce_batch(binding_aligned(x), false, true, "mean_batch"); }
Tensor sum_squares_batch(const Tensor& x) { return reduce_batch(binding_aligned(x), true, false, "sum_squares_batch"); }

}  // namespace heatnet::ops
