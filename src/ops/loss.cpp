#include "heatnet/ops/loss.hpp"

#include <bit>
#include <cstdlib>
#include <string>
#include <utility>

#include "heatnet/ops/reduce.hpp"
#include "launch.hpp"
#include "env_switch.hpp"
#include "texel_input.hpp"

namespace heatnet::ops {
namespace {

struct CePush {
  uint32_t C, inner, pixels;
  int32_t ignore_index;
  uint32_t mode;
};
struct SoftPush {
  uint32_t C, inner, pixels;
  float inv_pixels;
};
struct MsePush {
  uint32_t count;
  float target, scale;
};

CePush check_hard(const Tensor& logits, const Tensor& labels, const CrossEntropyOptions& o, const Tensor& weights,
                  const char* op) {
  detail::check_dtype(logits, DType::F32, op, "logits");
  detail::check_rank(logits, 4, op, "logits");
  detail::check_dtype(labels, DType::I32, op, "labels");
  detail::require(labels.shape() == detail::pixel_shape(logits), op,
                  "labels " + shape_string(labels.shape()) + " must be (N, H, W) of logits " +
                      shape_string(logits.shape()));
  if (weights.defined()) {
    detail::check_dtype(weights, DType::F32, op, "weights");
    detail::check_same_shape(weights, labels, op, "weights", "labels");
  }
  auto lay = detail::channel_layout(logits, op, "logits");
  return {lay.C, lay.inner, lay.pixels, o.ignore_index, uint32_t(o.normalize)};
}

// Up to 16 channels the quad kernels keep the logits in registers between their channel
// passes (-DCMAX variants, the same bits): the variant's suffix, "" for the kernels that read
// them again. HEATNET_CE_LEGACY=1 keeps the rereads (benchmarks).
std::string cached_channels(uint32_t C) {
  static const bool legacy = detail::env_switch("HEATNET_CE_LEGACY");
  return legacy || C > 16 ? "" : C <= 12 ? "_c12" : "_c16";
}

// The quad kernel's suffix and constants: the register-kept texel kernels take the channel
// count as a specialization constant (-DSPEC_C "_exact" variants: the loops end at C when
// compiled, the same bits; HEATNET_MEM9_LEGACY=1 keeps the CMAX-bounded ones).
std::pair<std::string, gpu::SpecConstants> quad_variant(const std::string& cached, bool texel, uint32_t C) {
  if (texel && !detail::mem9_legacy()) return {"_exact_texel", {gpu::SpecConstant::u32(0, C)}};
  return {cached + (texel ? "_texel" : ""), {}};
}

// Per-pixel numerators and denominator shares (ce_pixel.comp), by batch pieces.
std::pair<Tensor, Tensor> hard_pixels(const Tensor& logits, const Tensor& labels, const Tensor& weights,
                                      CePush push, const char* op) {
  Shape ps = labels.shape();
  Tensor num(detail::device_of(logits), ps), den(detail::device_of(logits), ps);
  detail::for_pieces(logits.dim(0), detail::batch_rows(op, {&logits}), [&](int64_t b, int64_t e) {
    Tensor xs = logits.slice_rows(b, e), ls = labels.slice_rows(b, e), ws = detail::rows_of(weights, b, e);
    Tensor ns = num.slice_rows(b, e), ds = den.slice_rows(b, e);
    push.pixels = detail::u32(ls.numel());
    const detail::ChannelLayout lay{push.C, push.inner, push.pixels};
    const bool quad = detail::quad_pixels(lay);  // four pixels a lane, the same bits
    const std::string cached = cached_channels(push.C);
    // The register-kept quad kernels read logits and labels through texel views where allowed.
    const bool texel = quad && !cached.empty() && detail::texel_views_ok({xs.span(), ls.span()}, 16);
    const gpu::Arg xa = texel ? detail::vec4_texels(xs.span()) : gpu::Arg(xs.span());
    const gpu::Arg la = texel ? gpu::texel(ls.span(), VK_FORMAT_R32G32B32A32_SINT) : gpu::Arg(ls.span());
    const auto [tail, specs] = quad_variant(cached, texel, push.C);
    if (weights.defined() && quad)
      detail::launch_quads(logits, ("loss/ce_pixel_weighted_quad" + tail).c_str(), {xa, la, ns.span(), ds.span(), ws.span()},
                           push, lay, specs);
    else if (weights.defined())
      detail::launch(logits, "loss/ce_pixel_weighted", {xs.span(), ls.span(), ns.span(), ds.span(), ws.span()}, push,
                     push.pixels);
    else if (quad)
      detail::launch_quads(logits, ("loss/ce_pixel_quad" + tail).c_str(), {xa, la, ns.span(), ds.span()}, push, lay,
                           specs);
    else
      detail::launch(logits, "loss/ce_pixel", {xs.span(), ls.span(), ns.span(), ds.span()}, push, push.pixels);
  });
  return {num, den};
}

// The denominator shares alone (ce_den.comp): what the backward needs of the forward's pass.
Tensor hard_den(const Tensor& logits, const Tensor& labels, const Tensor& weights, CePush push, const char* op) {
  Tensor den(detail::device_of(logits), labels.shape());
  detail::for_pieces(labels.dim(0), detail::batch_rows(op, {&labels, &weights}), [&](int64_t b, int64_t e) {
    Tensor ls = labels.slice_rows(b, e), ds = den.slice_rows(b, e), ws = detail::rows_of(weights, b, e);
    push.pixels = detail::u32(ls.numel());
    if (weights.defined())
      detail::launch(logits, "loss/ce_den_weighted", {ls.span(), ds.span(), ws.span()}, push, push.pixels);
    else
      detail::launch(logits, "loss/ce_den", {ls.span(), ds.span()}, push, push.pixels);
  });
  return den;
}

// sum(hard_den(...)) without the shares: ce_den_strands.comp makes the sum's strands from the
// labels (and weights) through texel views, the same bits, where the pixels are whole groups
// of the sum (2048) and the views are allowed; an undefined tensor otherwise (and with
// HEATNET_MEM9_LEGACY=1).
Tensor hard_den_sum(const Tensor& logits, const Tensor& labels, const Tensor& weights, CePush push) {
  const uint64_t pixels = uint64_t(labels.numel()), groups = pixels / 2048;
  if (detail::mem9_legacy() || pixels == 0 || pixels % 2048 != 0 ||
      !detail::texel_views_ok({labels.span()}, 16) || (weights.defined() && !detail::texel_views_ok({weights.span()}, 16)))
    return {};
  // The strands (a float per 8 pixels) in one binding.
  if (groups * 256 * 4 > detail::device_of(logits).profile().max_storage_range) return {};
  Tensor part(detail::device_of(logits), {int64_t(groups * 256)});
  push.pixels = detail::u32(int64_t(pixels));
  const gpu::Arg la = gpu::texel(labels.span(), VK_FORMAT_R32G32B32A32_SINT);
  if (weights.defined())
    detail::launch(logits, "loss/ce_den_strands_weighted", {la, part.span(), detail::vec4_texels(weights.span())}, push,
                   groups * 64);
  else
    detail::launch(logits, "loss/ce_den_strands", {la, part.span()}, push, groups * 64);
  return detail::reduce_flat_from_strands(part, groups);
}

void check_scalar(const Tensor& g, const char* op) {
  detail::check_dtype(g, DType::F32, op, "grad_loss");
  detail::require(g.numel() == 1, op, "grad_loss must hold one value, got " + shape_string(g.shape()));
}

SoftPush check_soft(const Tensor& logits, const Tensor& targets, const char* op) {
  detail::check_dtype(logits, DType::F32, op, "logits");
  detail::check_dtype(targets, DType::F32, op, "targets");
  detail::check_same_shape(logits, targets, op, "logits", "targets");
  auto lay = detail::channel_layout(logits, op, "logits");
  return {lay.C, lay.inner, lay.pixels, 1.0f / float(lay.pixels)};
}

void check_mse(const Tensor& a, const char* op) { detail::check_dtype(a, DType::F32, op, "input"); }

template <class Fn>
void elementwise(const Tensor& a, Fn&& fn) {
  detail::for_pieces(a.numel(), detail::chunk_elements(a), fn);
}
gpu::BufferSpan piece(const Tensor& t, int64_t b, int64_t e) { return detail::flat_range(t, b, e).span(); }

}  // namespace

Tensor cross_entropy(const Tensor& logits, const Tensor& labels, const CrossEntropyOptions& o, const Tensor& weights) {
  CePush push = check_hard(logits, labels, o, weights, "cross_entropy");
  auto [num, den] = hard_pixels(logits, labels, weights, push, "cross_entropy");
  Tensor n = sum(num), d = sum(den), out(detail::device_of(logits), {1});
  detail::launch(logits, "loss/divide", {n.span(), d.span(), out.span()}, 1);
  return out;
}

Tensor cross_entropy_backward(const Tensor& grad_loss, const Tensor& logits, const Tensor& labels,
                              const CrossEntropyOptions& o, const Tensor& weights) {
  const char* op = "cross_entropy_backward";
  check_scalar(grad_loss, op);
  CePush push = check_hard(logits, labels, o, weights, op);
  // The mean's denominator: a constant for All, else the forward's per-pixel shares summed again.
  Tensor d(detail::device_of(logits), {1});
  if (o.normalize == CeNormalize::All)
    detail::stream_of(logits).fill(d.span(), std::bit_cast<uint32_t>(float(labels.numel())));
  else if (Tensor fused = hard_den_sum(logits, labels, weights, push); fused.defined())
    d = fused;
  else
    d = sum(hard_den(logits, labels, weights, push, op));
  Tensor gx(detail::device_of(logits), logits.shape());
  detail::for_pieces(logits.dim(0), detail::batch_rows(op, {&logits}), [&](int64_t b, int64_t e) {
    Tensor xs = logits.slice_rows(b, e), ls = labels.slice_rows(b, e), ws = detail::rows_of(weights, b, e);
    Tensor gs = gx.slice_rows(b, e);
    push.pixels = detail::u32(ls.numel());
    const detail::ChannelLayout lay{push.C, push.inner, push.pixels};
    const bool quad = detail::quad_pixels(lay);  // four pixels a lane, the same bits
    const std::string cached = cached_channels(push.C);
    const bool texel = quad && !cached.empty() && detail::texel_views_ok({xs.span(), ls.span()}, 16);
    const gpu::Arg xa = texel ? detail::vec4_texels(xs.span()) : gpu::Arg(xs.span());
    const gpu::Arg la = texel ? gpu::texel(ls.span(), VK_FORMAT_R32G32B32A32_SINT) : gpu::Arg(ls.span());
    const auto [tail, specs] = quad_variant(cached, texel, push.C);
    if (weights.defined() && quad)
      detail::launch_quads(logits, ("loss/ce_backward_weighted_quad" + tail).c_str(),
                           {xa, la, grad_loss.span(), d.span(), gs.span(), ws.span()}, push, lay, specs);
    else if (weights.defined())
      detail::launch(logits, "loss/ce_backward_weighted",
                     {xs.span(), ls.span(), grad_loss.span(), d.span(), gs.span(), ws.span()}, push, push.pixels);
    else if (quad)
      detail::launch_quads(logits, ("loss/ce_backward_quad" + tail).c_str(),
                           {xa, la, grad_loss.span(), d.span(), gs.span()}, push, lay, specs);
    else
      detail::launch(logits, "loss/ce_backward", {xs.span(), ls.span(), grad_loss.span(), d.span(), gs.span()}, push,
                     push.pixels);
  });
  return gx;
}

Tensor cross_entropy_soft(const Tensor& logits, const Tensor& targets) {
  check_soft(logits, targets, "cross_entropy_soft");
  const char* op = "cross_entropy_soft";
  Tensor num(detail::device_of(logits), detail::pixel_shape(logits));
  detail::for_pieces(logits.dim(0), detail::batch_rows(op, {&logits}), [&](int64_t b, int64_t e) {
    Tensor xs = logits.slice_rows(b, e), ts = targets.slice_rows(b, e), ns = num.slice_rows(b, e);
    auto lay = detail::channel_layout(xs, op, "logits");
    detail::launch(logits, "loss/ce_soft_pixel", {xs.span(), ts.span(), ns.span()}, lay, lay.pixels);
  });
  return mean(num);
}

Tensor cross_entropy_soft_backward(const Tensor& grad_loss, const Tensor& logits, const Tensor& targets) {
  const char* op = "cross_entropy_soft_backward";
  check_scalar(grad_loss, op);
  SoftPush push = check_soft(logits, targets, op);
  Tensor gx(detail::device_of(logits), logits.shape());
  detail::for_pieces(logits.dim(0), detail::batch_rows(op, {&logits}), [&](int64_t b, int64_t e) {
    Tensor xs = logits.slice_rows(b, e), ts = targets.slice_rows(b, e), gs = gx.slice_rows(b, e);
    push.pixels = detail::u32(xs.numel() / std::max<int64_t>(xs.dim(1), 1));
    detail::launch(logits, "loss/ce_soft_backward", {xs.span(), ts.span(), grad_loss.span(), gs.span()}, push,
                   push.pixels);
  });
  return gx;
}

Tensor mse(const Tensor& a, const Tensor& b) {
  check_mse(a, "mse");
  detail::check_dtype(b, DType::F32, "mse", "target");
  detail::check_same_shape(a, b, "mse", "input", "target");
  Tensor d(detail::device_of(a), a.shape());
  elementwise(a, [&](int64_t s, int64_t e) {
    detail::launch(a, "loss/mse_diff", {piece(a, s, e), piece(b, s, e), piece(d, s, e)}, MsePush{detail::u32(e - s), 0, 1},
                   uint64_t(e - s));
  });
  return detail::reduce_flat(d, true, 1.0 / double(a.numel()));
}

Tensor mse(const Tensor& a, float target) {
  check_mse(a, "mse");
  Tensor d(detail::device_of(a), a.shape());
  elementwise(a, [&](int64_t s, int64_t e) {
    detail::launch(a, "loss/mse_diff_const", {piece(a, s, e), piece(d, s, e)}, MsePush{detail::u32(e - s), target, 1},
                   uint64_t(e - s));
  });
  return detail::reduce_flat(d, true, 1.0 / double(a.numel()));
}

Tensor mse_backward(const Tensor& grad_loss, const Tensor& a, const Tensor& b) {
  const char* op = "mse_backward";
  check_scalar(grad_loss, op);
  check_mse(a, op);
  detail::check_dtype(b, DType::F32, op, "target");
  detail::check_same_shape(a, b, op, "input", "target");
  Tensor g(detail::device_of(a), a.shape());
  elementwise(a, [&](int64_t s, int64_t e) {
    MsePush push{detail::u32(e - s), 0, float(2.0 / double(a.numel()))};
    detail::launch(a, "loss/mse_backward", {piece(a, s, e), piece(b, s, e), piece(g, s, e), grad_loss.span()}, push,
                   uint64_t(e - s));
  });
  return g;
}

Tensor mse_backward(const Tensor& grad_loss, const Tensor& a, float target) {
  const char* op = "mse_backward";
  check_scalar(grad_loss, op);
  check_mse(a, op);
  Tensor g(detail::device_of(a), a.shape());
  elementwise(a, [&](int64_t s, int64_t e) {
    MsePush push{detail::u32(e - s), target, float(2.0 / double(a.numel()))};
    detail::launch(a, "loss/mse_backward_const", {piece(a, s, e), piece(g, s, e), grad_loss.span()}, push,
                   uint64_t(e - s));
  });
  return g;
}

}  // namespace heatnet::ops
