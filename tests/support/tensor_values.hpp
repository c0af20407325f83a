#pragma once
// Tensor contents for the bit-equality tests: several results as one float list.
#include <initializer_list>
#include <vector>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::test {

inline std::vector<float> joined(std::initializer_list<Tensor> ts) {
  std::vector<float> v;
  for (const Tensor& t : ts) {
    auto part = t.to_vector<float>();
    v.insert(v.end(), part.begin(), part.end());
  }
  return v;
}

}  // namespace heatnet::test
