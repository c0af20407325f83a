#include "heatnet/ops/optim.hpp"

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "launch.hpp"
#include "texel_input.hpp"

namespace heatnet::ops {
namespace {

struct SgdPush {
  uint32_t count;
  float lr, momentum, dampening, weight_decay;
  uint32_t nesterov, first;
};
struct RmspropPush {
  uint32_t count;
  float lr, alpha, eps, weight_decay, momentum;
  uint32_t centered;
};
struct AdamPush {
  uint32_t count;
  float lr, beta1, beta2, eps, weight_decay, step_size, bc2_sqrt;
  uint32_t amsgrad, decoupled;
};

void check(const Tensor& param, const Tensor& grad, const char* op) {
  detail::check_dtype(param, DType::F32, op, "param");
  detail::check_dtype(grad, DType::F32, op, "grad");
  detail::require(param.numel() == grad.numel(), op,
                  "param " + shape_string(param.shape()) + " and grad " + shape_string(grad.shape()) +
                      " differ in size");
}

// The state buffer, made (zeroed) on first use; an unused binding gets the parameter itself
// (never read or written by the kernel then) so every dispatch binds the same layout.
Tensor state_buffer(Tensor& s, const Tensor& param, bool used, bool* fresh = nullptr) {
  if (fresh) *fresh = false;
  if (!used) return param;
  if (!s.defined()) {
    s = Tensor(detail::device_of(param), param.shape());
    detail::stream_of(param).fill(s.span(), 0);
    if (fresh) *fresh = true;
  }
  detail::require(s.numel() == param.numel(), "optimiser", "state buffer size does not match the parameter");
  return s;
}

// Calls fn(count, pieces) over element ranges that each fit one binding.
template <class Fn>
void for_chunks(const Tensor& param, std::initializer_list<const Tensor*> tensors, Fn&& fn) {
  detail::for_pieces(param.numel(), detail::chunk_elements(param), [&](int64_t b, int64_t e) {
    std::vector<Tensor> pieces;
    for (const Tensor* t : tensors) pieces.push_back(detail::flat_range(*t, b, e));
    fn(detail::u32(e - b), pieces);
  });
}

// On CPU devices, chunks of whole vec4s whose every piece allows a texel view run the
// -DTEXEL -DVEC4 kernel (`shader` + "_vec4_texel": the writable pieces bound as storage
// buffers, then every piece again, read through rgba32f views); else the scalar kernel.
template <class Push>
void step(const Tensor& param, const char* shader, uint32_t n, const std::vector<Tensor>& t,
          std::initializer_list<size_t> written, Push push) {
  bool texel = n % 4 == 0;
  for (const Tensor& x : t) texel = texel && detail::texel_views_ok({x.span()}, 16);
  std::vector<gpu::Arg> args;
  if (texel) {
    for (size_t w : written) args.push_back(t[w].span());
    for (const Tensor& x : t) args.push_back(detail::vec4_texels(x.span()));
    push.count = n / 4;
  } else {
    for (const Tensor& x : t) args.push_back(x.span());
  }
  if (push.count == 0) return;
  gpu::Device& dev = detail::device_of(param);
  gpu::Kernel& k = dev.kernels().get(texel ? std::string(shader) + "_vec4_texel" : std::string(shader));
  dev.stream().dispatch_raw(k, std::span<const gpu::Arg>(args), &push, sizeof(Push), dev.stream().groups_for(k, push.count));
}

}  // namespace

void sgd_step(const Tensor& param, const Tensor& grad, SgdState& st, const SgdOptions& o) {
  check(param, grad, "sgd_step");
  detail::require(!o.nesterov || (o.momentum > 0 && o.dampening == 0), "sgd_step",
                  "nesterov momentum requires a momentum and zero dampening");
  bool first = false;
  Tensor buf = state_buffer(st.momentum_buffer, param, o.momentum != 0, &first);
  for_chunks(param, {&param, &grad, &buf}, [&](uint32_t n, const std::vector<Tensor>& t) {
    SgdPush push{n, o.lr, o.momentum, o.dampening, o.weight_decay, o.nesterov, first};
    step(param, "optim/sgd", n, t, {0, 2}, push);
  });
}

void rmsprop_step(const Tensor& param, const Tensor& grad, RmspropState& st, const RmspropOptions& o) {
  check(param, grad, "rmsprop_step");
  Tensor v = state_buffer(st.square_avg, param, true);
  Tensor m = state_buffer(st.grad_avg, param, o.centered);
  Tensor b = state_buffer(st.momentum_buffer, param, o.momentum > 0);
  for_chunks(param, {&param, &grad, &v, &m, &b}, [&](uint32_t n, const std::vector<Tensor>& t) {
    RmspropPush push{n, o.lr, o.alpha, o.eps, o.weight_decay, o.momentum, o.centered};
    step(param, "optim/rmsprop", n, t, {0, 2, 3, 4}, push);
  });
}

void adam_step(const Tensor& param, const Tensor& grad, AdamState& st, const AdamOptions& o) {
  check(param, grad, "adam_step");
  Tensor m = state_buffer(st.exp_avg, param, true);
  Tensor v = state_buffer(st.exp_avg_sq, param, true);
  Tensor x = state_buffer(st.max_exp_avg_sq, param, o.amsgrad);
  st.step += 1;
  double steps = double(st.step);
  double step_size = double(o.lr) / (1.0 - std::pow(double(o.beta1), steps));
  double bc2_sqrt = std::sqrt(1.0 - std::pow(double(o.beta2), steps));
  for_chunks(param, {&param, &grad, &m, &v, &x}, [&](uint32_t n, const std::vector<Tensor>& t) {
    AdamPush push{n, o.lr, o.beta1, o.beta2, o.eps, o.weight_decay, float(step_size), float(bc2_sqrt), o.amsgrad,
                  o.decoupled};
    step(param, "optim/adam", n, t, {0, 2, 3, 4}, push);
  });
}

}  // namespace heatnet::ops
