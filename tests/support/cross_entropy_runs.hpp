#pragma once
// Every cross-entropy result of one input, for the bit-equality tests of its kernels: the
// loss and its backward, without and with per-pixel weights, under each normalisation.
#include <vector>

#include "heatnet/ops/loss.hpp"
#include "support/tensor_values.hpp"

namespace heatnet::test {

inline std::vector<float> cross_entropy_every_mode(const Tensor& g, const Tensor& x, const Tensor& labels,
                                                   const Tensor& w) {
  std::vector<float> v;
  for (ops::CeNormalize mode : {ops::CeNormalize::Weights, ops::CeNormalize::Counted, ops::CeNormalize::All}) {
    ops::CrossEntropyOptions o;
    o.normalize = mode;
    std::vector<float> part = joined({ops::cross_entropy(x, labels, o), ops::cross_entropy(x, labels, o, w),
                                      ops::cross_entropy_backward(g, x, labels, o),
                                      ops::cross_entropy_backward(g, x, labels, o, w)});
    v.insert(v.end(), part.begin(), part.end());
  }
  return v;
}

}  // namespace heatnet::test
