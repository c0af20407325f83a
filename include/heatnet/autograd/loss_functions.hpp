#pragma once
// Differentiable losses and channel softmax on Vars (the ops of ops/loss.hpp, ops/softmax.hpp
// recorded on the tape). Labels, weights and targets given as Tensors are constants.
#include "heatnet/autograd/var.hpp"
#include "heatnet/ops/loss.hpp"

namespace heatnet::autograd {

Var softmax(const Var& x);
Var log_softmax(const Var& x);
Var cross_entropy(const Var& logits, const Tensor& labels, const ops::CrossEntropyOptions& options = {},
                  const Tensor& weights = {});
Var cross_entropy_soft(const Var& logits, const Tensor& targets);
Var mse(const Var& a, const Var& b);
Var mse(const Var& a, float target);

}  // namespace heatnet::autograd
