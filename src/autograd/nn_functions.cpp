#include "heatnet/autograd/nn_functions.hpp"

#include "heatnet/autograd/flop_counter.hpp"
#include "heatnet/ops/activation.hpp"
#include "heatnet/ops/batchnorm.hpp"
#include "heatnet/ops/channels.hpp"
#include "heatnet/ops/dropout.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "heatnet/ops/reduce.hpp"
#include "heatnet/ops/resize.hpp"

namespace heatnet::autograd {

using Grads = std::vector<Tensor>;

Var conv2d(const Var& x, const Var& weight, const Var& bias, const ops::Conv2dParams& params) {
  Tensor v = x.value(), w = weight.value();
  Tensor b = bias.defined() ? bias.value() : Tensor();
  std::vector<Var> inputs{x, weight};
  if (bias.defined()) inputs.push_back(bias);
  bool need_x = x.requires_grad(), need_w = weight.requires_grad(), has_b = bias.defined();
  bool need_b = has_b && bias.requires_grad();
  const double flops = ops::conv2d_flops(v.shape(), w.shape(), params);
  ConvFlopCounter::add(flops);
  return record(ops::conv2d(v, w, has_b ? &b : nullptr, params), inputs,
                [v, w, params, need_x, need_w, need_b, has_b, flops](const Tensor& g) {
                  ConvFlopCounter::add(flops * (int(need_x) + int(need_w)));
                  auto r = ops::conv2d_backward(g, v, w, need_x, need_w, need_b, params);
                  Grads out{r.grad_input, r.grad_weight};
                  if (has_b) out.push_back(r.grad_bias);
                  return out;
                },
                "conv2d");
}

Var add(const Var& a, const Var& b) {
  Shape bs = b.shape();
  return record(ops::add(a.value(), b.value()), {a, b},
                [bs](const Tensor& g) {
                  auto r = ops::add_backward(g, bs);
                  return Grads{r.grad_a, r.grad_b};
                },
                "add");
}

Var sub(const Var& a, const Var& b) {
  Shape bs = b.shape();
  return record(ops::sub(a.value(), b.value()), {a, b},
                [bs](const Tensor& g) {
                  auto r = ops::sub_backward(g, bs);
                  return Grads{r.grad_a, r.grad_b};
                },
                "sub");
}

Var mul(const Var& a, const Var& b) {
  Tensor va = a.value(), vb = b.value();
  return record(ops::mul(va, vb), {a, b},
                [va, vb](const Tensor& g) {
                  auto r = ops::mul_backward(g, va, vb);
                  return Grads{r.grad_a, r.grad_b};
                },
                "mul");
}

Var scale(const Var& x, float s) {
  return record(ops::scale(x.value(), s), {x}, [s](const Tensor& g) { return Grads{ops::scale(g, s)}; }, "scale");
}

Var sum(const Var& x) {
  Shape shape = x.shape();
  return record(ops::sum(x.value()), {x}, [shape](const Tensor& g) { return Grads{ops::sum_backward(g, shape)}; },
                "sum");
}

Var mean(const Var& x) {
  Shape shape = x.shape();
  return record(ops::mean(x.value()), {x}, [shape](const Tensor& g) { return Grads{ops::mean_backward(g, shape)}; },
                "mean");
}

Var relu(const Var& x) {
  Tensor v = x.value();
  return record(ops::relu(v), {x}, [v](const Tensor& g) { return Grads{ops::relu_backward(g, v)}; }, "relu");
}

Var leaky_relu(const Var& x, float slope) {
  Tensor v = x.value();
  return record(ops::leaky_relu(v, slope), {x},
                [v, slope](const Tensor& g) { return Grads{ops::leaky_relu_backward(g, v, slope)}; }, "leaky_relu");
}

Var prelu(const Var& x, const Var& weight) {
  Tensor v = x.value(), w = weight.value();
  return record(ops::prelu(v, w), {x, weight},
                [v, w](const Tensor& g) {
                  auto r = ops::prelu_backward(g, v, w);
                  return Grads{r.grad_input, r.grad_weight};
                },
                "prelu");
}

Var batch_norm(const Var& x, const Var& weight, const Var& bias, const Tensor& running_mean,
               const Tensor& running_var, bool training, float momentum, float eps) {
  Tensor v = x.value();
  Tensor w = weight.defined() ? weight.value() : Tensor();
  Tensor b = bias.defined() ? bias.value() : Tensor();
  std::vector<Var> inputs{x};
  if (weight.defined()) inputs.push_back(weight);
  if (bias.defined()) inputs.push_back(bias);
  auto pack = [has_w = weight.defined(), has_b = bias.defined()](const ops::BatchNormGrads& r) {
    Grads out{r.grad_input};
    if (has_w) out.push_back(r.grad_weight);
    if (has_b) out.push_back(r.grad_bias);
    return out;
  };
  if (training) {
    auto r = ops::batch_norm_train(v, w, b, running_mean, running_var, momentum, eps);
    return record(r.output, inputs,
                  [v, w, mean = r.saved_mean, invstd = r.saved_invstd, pack](const Tensor& g) {
                    return pack(ops::batch_norm_backward(g, v, w, mean, invstd));
                  },
                  "batch_norm");
  }
  return record(ops::batch_norm_eval(v, w, b, running_mean, running_var, eps), inputs,
                [v, w, running_mean, running_var, eps, pack](const Tensor& g) {
                  return pack(ops::batch_norm_eval_backward(g, v, w, running_mean, running_var, eps));
                },
                "batch_norm_eval");
}

Var max_pool2d(const Var& x, const ops::Pool2d& p) {
  auto r = ops::max_pool2d(x.value(), p);
  Shape shape = x.shape();
  return record(r.output, {x},
                [indices = r.indices, shape, p](const Tensor& g) {
                  return Grads{ops::max_pool2d_backward(g, indices, shape, p)};
                },
                "max_pool2d");
}

Var adaptive_avg_pool2d(const Var& x, int64_t out_h, int64_t out_w) {
  Shape shape = x.shape();
  return record(ops::adaptive_avg_pool2d(x.value(), out_h, out_w), {x},
                [shape](const Tensor& g) { return Grads{ops::adaptive_avg_pool2d_backward(g, shape)}; },
                "adaptive_avg_pool2d");
}

Var resize_bilinear(const Var& x, int64_t out_h, int64_t out_w, bool align_corners) {
  Shape shape = x.shape();
  return record(ops::resize_bilinear(x.value(), out_h, out_w, align_corners), {x},
                [shape, align_corners](const Tensor& g) {
                  return Grads{ops::resize_bilinear_backward(g, shape, align_corners)};
                },
                "resize_bilinear");
}

Var channel_concat(const std::vector<Var>& parts) {
  std::vector<Tensor> values;
  std::vector<int64_t> channels;
  for (const Var& p : parts) {
    values.push_back(p.value());
    channels.push_back(p.value().dim(1));
  }
  return record(ops::channel_concat(values), parts,
                [channels](const Tensor& g) { return ops::channel_concat_backward(g, channels); }, "channel_concat");
}

Var channel_slice(const Var& x, int64_t begin, int64_t end) {
  int64_t channels = x.value().dim(1);
  return record(ops::channel_slice(x.value(), begin, end), {x},
                [channels, begin](const Tensor& g) { return Grads{ops::channel_slice_backward(g, channels, begin)}; },
                "channel_slice");
}

Var dropout2d(const Var& x, float p, uint64_t seed, bool training) {
  if (!training || p <= 0.0f) return x;
  return record(ops::dropout2d(x.value(), p, seed, true), {x},
                [p, seed](const Tensor& g) { return Grads{ops::dropout2d_backward(g, p, seed)}; }, "dropout2d");
}

}  // namespace heatnet::autograd
