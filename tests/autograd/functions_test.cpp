// The Var wrappers wire each op's backward to the right inputs: a composite graph's gradient
// equals the chain of backward kernels applied by hand, bit for bit (same kernels, same order).
#include <catch2/catch.hpp>

#include "heatnet/autograd/image_functions.hpp"
#include "heatnet/autograd/loss_functions.hpp"
#include "heatnet/ops/grid_sample.hpp"
#include "heatnet/ops/softmax.hpp"
#include "support/op_check.hpp"

using namespace heatnet;
using namespace heatnet::autograd;

TEST_CASE("calibration-style graph: blur(sobel(grid_sample(image))) to an MSE") {
  const int64_t n = 2, c = 1, h = 9, w = 11, ho = 7, wo = 8;
  Tensor image = Tensor::from<float>({n, c, h, w}, test::random_floats(size_t(n * c * h * w), 1));
  Tensor grid_t = Tensor::from<float>({n, ho, wo, 2}, test::random_floats(size_t(n * ho * wo * 2), 2, -0.9f, 0.9f));
  Var img(image, true), grid(grid_t, true);
  Var loss = mse(gaussian_blur(sobel(grid_sample(img, grid), ops::Axis::X), 5, 1.5), 0.0f);
  backward(loss);

  // The same chain by hand.
  Tensor s = ops::grid_sample(image, grid_t);
  Tensor e = ops::sobel(s, ops::Axis::X);
  Tensor b = ops::gaussian_blur(e, 5, 1.5);
  Tensor g_b = ops::mse_backward(Tensor::full({1}, 1.0f), b, 0.0f);
  Tensor g_e = ops::gaussian_blur_backward(g_b, 5, 1.5);
  Tensor g_s = ops::sobel_backward(g_e, ops::Axis::X);
  auto want_img = ops::grid_sample_backward_input(g_s, grid_t, image.shape()).to_vector<float>();
  auto want_grid = ops::grid_sample_backward_grid(g_s, image, grid_t).to_vector<float>();
  CHECK(img.grad().to_vector<float>() == want_img);
  CHECK(grid.grad().to_vector<float>() == want_grid);
}

TEST_CASE("segmentation-style graph: cross entropy and an LSGAN term on shared logits") {
  const int64_t n = 1, k = 5, h = 3, w = 4;
  Tensor logits_t = Tensor::from<float>({n, k, h, w}, test::random_floats(size_t(n * k * h * w), 3, -2, 2));
  std::vector<int32_t> lab(size_t(n * h * w));
  for (size_t i = 0; i < lab.size(); ++i) lab[i] = int32_t(i % size_t(k));
  Tensor labels = Tensor::from<int32_t>({n, h, w}, lab);
  Var logits(logits_t, true);
  Var ce = cross_entropy(logits, labels);
  Var adv = mse(softmax(logits), 1.0f);
  backward(ce);
  backward(adv);  // a second graph on the same leaf: gradients accumulate
  Tensor one = Tensor::full({1}, 1.0f);
  auto g1 = ops::cross_entropy_backward(one, logits_t, labels).to_vector<float>();
  Tensor y = ops::softmax(logits_t);
  auto g2 = ops::softmax_backward(ops::mse_backward(one, y, 1.0f), y).to_vector<float>();
  auto got = logits.grad().to_vector<float>();
  for (size_t i = 0; i < got.size(); ++i) REQUIRE(got[i] == g1[i] + g2[i]);
}
