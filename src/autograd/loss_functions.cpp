#include "heatnet/autograd/loss_functions.hpp"

#include "heatnet/ops/softmax.hpp"

namespace heatnet::autograd {

Var softmax(const Var& x) {
  Tensor y = ops::softmax(x.value());
  return record(y, {x}, [y](const Tensor& g) { return std::vector<Tensor>{ops::softmax_backward(g, y)}; }, "softmax");
}

Var log_softmax(const Var& x) {
  Tensor y = ops::log_softmax(x.value());
  return record(y, {x}, [y](const Tensor& g) { return std::vector<Tensor>{ops::log_softmax_backward(g, y)}; },
                "log_softmax");
}

Var cross_entropy(const Var& logits, const Tensor& labels, const ops::CrossEntropyOptions& options,
                  const Tensor& weights) {
  Tensor x = logits.value();
  return record(ops::cross_entropy(x, labels, options, weights), {logits},
                [x, labels, options, weights](const Tensor& g) {
                  return std::vector<Tensor>{ops::cross_entropy_backward(g, x, labels, options, weights)};
                },
                "cross_entropy");
}

Var cross_entropy_soft(const Var& logits, const Tensor& targets) {
  Tensor x = logits.value();
  return record(ops::cross_entropy_soft(x, targets), {logits},
                [x, targets](const Tensor& g) { return std::vector<Tensor>{ops::cross_entropy_soft_backward(g, x, targets)}; },
                "cross_entropy_soft");
}

Var mse(const Var& a, const Var& b) {
  Tensor va = a.value(), vb = b.value();
  return record(ops::mse(va, vb), {a, b},
                [va, vb, need_b = b.requires_grad()](const Tensor& g) {
                  Tensor ga = ops::mse_backward(g, va, vb);
                  // d/db = -d/da: the same kernel with the roles swapped.
                  Tensor gb = need_b ? ops::mse_backward(g, vb, va) : Tensor();
                  return std::vector<Tensor>{ga, gb};
                },
                "mse");
}

Var mse(const Var& a, float target) {
  Tensor va = a.value();
  return record(ops::mse(va, target), {a},
                [va, target](const Tensor& g) { return std::vector<Tensor>{ops::mse_backward(g, va, target)}; }, "mse");
}

}  // namespace heatnet::autograd
