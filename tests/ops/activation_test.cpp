// ReLU, LeakyReLU and PReLU forward and backward against the double reference; the PReLU
// reference gradients against finite differences.
#include <catch2/catch.hpp>

#include <cmath>

#include "heatnet/error.hpp"
#include "heatnet/ops/activation.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/reference_nn.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
// {3, 4, 17} and {2, 3, 4, 6} hold whole vec4s (the second per channel too): the VEC4 kernels.
const Shape kShapes[] = {{2, 3, 5, 7}, {1, 1, 1, 1}, {3, 4, 17}, {2, 5, 9, 11}, {2, 3, 4, 6}};
}

TEST_CASE("relu and leaky_relu forward and backward match the reference") {
  for (const Shape& shape : kShapes) {
    auto x = random_floats(size_t(shape_numel(shape)), uint32_t(shape_numel(shape)));
    auto dy = random_floats(x.size(), 7);
    Tensor tx = Tensor::from(shape, x), tdy = Tensor::from(shape, dy);
    INFO("shape " << shape_string(shape));
    for (double slope : {0.0, 0.2, 0.01}) {
      auto y = slope == 0.0 ? ops::relu(tx) : ops::leaky_relu(tx, float(slope));
      auto g = slope == 0.0 ? ops::relu_backward(tdy, tx) : ops::leaky_relu_backward(tdy, tx, float(slope));
      // Exact: one multiply (or none) per element. The reference uses the float slope.
      double s = double(float(slope));
      CHECK(rel_l2(y.to_vector<float>(), ref::leaky(to_double(x), s)) <= 1e-7);
      CHECK(rel_l2(g.to_vector<float>(), ref::leaky_backward(to_double(dy), to_double(x), s)) <= 1e-7);
    }
  }
}

TEST_CASE("relu maps -inf to 0 and its gradient at 0 is 0") {
  std::vector<float> x{-INFINITY, -1.0f, 0.0f, 2.0f};
  auto y = ops::relu(Tensor::from({4}, x)).to_vector<float>();
  CHECK(y == std::vector<float>{0.0f, 0.0f, 0.0f, 2.0f});
  auto g = ops::relu_backward(Tensor::from({4}, std::vector<float>{1, 1, 1, 1}), Tensor::from({4}, x)).to_vector<float>();
  CHECK(g == std::vector<float>{0.0f, 0.0f, 0.0f, 1.0f});
}

TEST_CASE("prelu with a shared and a per-channel slope, forward and both gradients") {
  for (const Shape& shape : kShapes) {
    const int c = int(shape[1]), inner = int(shape_numel(shape) / (shape[0] * shape[1]));
    auto x = random_floats(size_t(shape_numel(shape)), uint32_t(c * 3));
    // Positive dy: the weight gradient then sums terms of one sign, so its relative error
    // measures the reduction, not the cancellation of a near-zero total.
    auto dy = random_floats(x.size(), 8, 0.1f, 1.0f);
    Tensor tx = Tensor::from(shape, x), tdy = Tensor::from(shape, dy);
    for (int wn : {1, c}) {
      auto w = random_floats(size_t(wn), 9, 0.0f, 0.5f);
      Tensor tw = Tensor::from({wn}, w);
      auto y = ops::prelu(tx, tw);
      auto g = ops::prelu_backward(tdy, tx, tw);
      INFO("shape " << shape_string(shape) << " weights " << wn);
      CHECK(rel_l2(y.to_vector<float>(), ref::prelu(to_double(x), c, inner, to_double(w))) <= 1e-7);
      CHECK(rel_l2(g.grad_input.to_vector<float>(),
                   ref::prelu_backward_input(to_double(dy), to_double(x), c, inner, to_double(w))) <= 1e-7);
      CHECK(g.grad_weight.shape() == tw.shape());
      CHECK(rel_l2(g.grad_weight.to_vector<float>(),
                   ref::prelu_backward_weight(to_double(dy), to_double(x), c, inner, size_t(wn))) <= 1e-5);
    }
  }
}

TEST_CASE("activations run in element chunks") {
  SmallChunks small(1024);
  Shape shape{3, 4, 11, 13};
  const int c = 4, inner = 143;
  auto x = random_floats(size_t(shape_numel(shape)), 51), dy = random_floats(x.size(), 52), w = random_floats(4, 53);
  Tensor tx = Tensor::from(shape, x), tw = Tensor::from({4}, w);
  CHECK(rel_l2(ops::leaky_relu(tx, 0.2f).to_vector<float>(), ref::leaky(to_double(x), double(0.2f))) <= 1e-7);
  auto g = ops::prelu_backward(Tensor::from(shape, dy), tx, tw);
  CHECK(rel_l2(g.grad_input.to_vector<float>(),
               ref::prelu_backward_input(to_double(dy), to_double(x), c, inner, to_double(w))) <= 1e-7);
  CHECK(rel_l2(g.grad_weight.to_vector<float>(), ref::prelu_backward_weight(to_double(dy), to_double(x), c, inner, 4)) <=
        1e-5);
}

TEST_CASE("the activation reference gradients agree with finite differences") {
  const int c = 3, inner = 4;
  auto x = to_double(random_floats(2 * c * inner, 61));
  auto dy = to_double(random_floats(x.size(), 62));
  auto w = to_double(random_floats(c, 63, 0.0f, 0.5f));
  auto fx = finite_difference_grad([&](const ref::Vec& v) { return ref::prelu(v, c, inner, w); }, x, dy);
  auto fw = finite_difference_grad([&](const ref::Vec& v) { return ref::prelu(x, c, inner, v); }, w, dy);
  CHECK(rel_l2(ref::prelu_backward_input(dy, x, c, inner, w), fx) <= 1e-6);
  CHECK(rel_l2(ref::prelu_backward_weight(dy, x, c, inner, size_t(c)), fw) <= 1e-6);
  auto fl = finite_difference_grad([&](const ref::Vec& v) { return ref::leaky(v, 0.2); }, x, dy);
  CHECK(rel_l2(ref::leaky_backward(dy, x, 0.2), fl) <= 1e-6);
}

TEST_CASE("activations validate their arguments") {
  Tensor x = Tensor::zeros({2, 3, 4, 4});
  CHECK_THROWS_WITH(ops::prelu(x, Tensor::zeros({4})), Catch::Contains("weight"));
  CHECK_THROWS_AS(ops::relu_backward(Tensor::zeros({2, 3, 4}), x), Error);
  CHECK_THROWS_AS(ops::relu(Tensor::zeros({4}, DType::I32)), Error);
}
