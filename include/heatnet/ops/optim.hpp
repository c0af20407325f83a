#pragma once
// One-kernel optimiser updates over a flat float32 parameter buffer, following torch.optim's
// single-tensor update rules and defaults (PyTorch 2.x, maximize=False). The parameter and
// state tensors are updated in place on the device; state buffers are created, zeroed, on the
// first step. Step counts live on the host and bias corrections are computed there in double.
#include <cstdint>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

struct SgdOptions {
  float lr = 1e-3f;
  float momentum = 0, dampening = 0, weight_decay = 0;
  bool nesterov = false;
};
struct SgdState {
  Tensor momentum_buffer;  // created on the first step when momentum != 0 (= the first d_p)
};
// d = g + wd p; with momentum: b = d (first step) else mu b + (1 - dampening) d,
// d = nesterov ? d + mu b : b; p -= lr d.
void sgd_step(const Tensor& param, const Tensor& grad, SgdState& state, const SgdOptions& options);

struct RmspropOptions {
  float lr = 1e-2f, alpha = 0.99f, eps = 1e-8f, weight_decay = 0, momentum = 0;
  bool centered = false;
};
struct RmspropState {
  Tensor square_avg, grad_avg, momentum_buffer;  // grad_avg when centered, buffer when momentum > 0
};
// g += wd p; v = alpha v + (1 - alpha) g^2; centered: m = alpha m + (1 - alpha) g, avg =
// sqrt(v - m^2) + eps, else avg = sqrt(v) + eps; momentum: b = mu b + g / avg, p -= lr b;
// else p -= lr g / avg.
void rmsprop_step(const Tensor& param, const Tensor& grad, RmspropState& state, const RmspropOptions& options);

struct AdamOptions {
  float lr = 1e-3f, beta1 = 0.9f, beta2 = 0.999f, eps = 1e-8f;
  float weight_decay = 0;  // Adam: added to the gradient; AdamW: decoupled, p *= 1 - lr wd
  bool amsgrad = false;
  bool decoupled = false;  // true: AdamW
  static AdamOptions adamw() {
    AdamOptions o;
    o.weight_decay = 1e-2f;
    o.decoupled = true;
    return o;
  }
};
struct AdamState {
  Tensor exp_avg, exp_avg_sq, max_exp_avg_sq;  // the last only with amsgrad
  int64_t step = 0;
};
// t += 1; m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2; vmax = max(vmax, v) with amsgrad;
// p -= lr / (1 - b1^t) * m / (sqrt(v or vmax) / sqrt(1 - b2^t) + eps).
void adam_step(const Tensor& param, const Tensor& grad, AdamState& state, const AdamOptions& options);

}  // namespace heatnet::ops
