// softmax / log-softmax over channels and their gradients against the double reference.
#include <catch2/catch.hpp>

#include "heatnet/ops/softmax.hpp"
#include "support/op_check.hpp"
#include "support/reference_losses.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

TEST_CASE("softmax and log_softmax match the reference, forward and backward") {
  const Shape shapes[] = {{2, 5, 3, 7}, {1, 13, 9, 11}, {3, 1, 4, 5}, {2, 4, 1, 1}, {2, 3, 5}, {1, 40, 3, 3}, {2, 100, 2, 3},
                          {2, 5, 4, 6}, {1, 9, 8, 12}, {1, 13, 2, 2}, {2, 16, 1, 4}, {1, 17, 2, 2}};
  // From {2, 5, 4, 6}: four pixels a lane, up to 12 or 16 channels kept in registers, 17 not.
  uint32_t seed = 1;
  for (const Shape& s : shapes) {
    size_t N = size_t(s[0]), C = size_t(s[1]), inner = size_t(shape_numel(s)) / (N * C);
    auto xv = random_floats(size_t(shape_numel(s)), seed++, -12, 12);  // peaked: y near 1
    auto gv = random_floats(xv.size(), seed++);
    Tensor x = Tensor::from<float>(s, xv), g = Tensor::from<float>(s, gv);
    for (bool log : {false, true}) {
      INFO("shape " << shape_string(s) << " log " << log);
      Tensor y = log ? ops::log_softmax(x) : ops::softmax(x);
      auto want = ref::softmax(to_double(xv), N, C, inner, log);
      CHECK(rel_l2(y.to_vector<float>(), want) <= 1e-5);
      Tensor gx = log ? ops::log_softmax_backward(g, y) : ops::softmax_backward(g, y);
      CHECK(rel_l2(gx.to_vector<float>(), ref::softmax_backward(to_double(gv), to_double(xv), N, C, inner, log)) <= 1e-5);
    }
  }
}

TEST_CASE("softmax with channels kept in registers gives the rereading kernels' bits") {
  // HEATNET_SOFTMAX_LEGACY=1 (read on every call) runs the kernels that read the channels again.
  uint32_t seed = 90;
  for (const Shape& s : {Shape{2, 9, 4, 8}, Shape{1, 12, 3, 4}, Shape{1, 13, 4, 4}, Shape{2, 16, 1, 8}, Shape{1, 3, 2, 4}})
    for (bool log : {false, true}) {
      INFO("shape " << shape_string(s) << " log " << log);
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++, -12, 12));
      auto run = [&] { return (log ? ops::log_softmax(x) : ops::softmax(x)).to_vector<float>(); };
      CHECK(same_bits_as_legacy("HEATNET_SOFTMAX_LEGACY", run));
    }
}

TEST_CASE("softmax reference gradients agree with finite differences") {
  auto x = to_double(random_floats(2 * 4 * 3, 7, -3, 3));
  auto g = to_double(random_floats(x.size(), 8));
  for (bool log : {false, true}) {
    auto f = [&](const ref::Vec& v) { return ref::softmax(v, 2, 4, 3, log); };
    CHECK(rel_l2(ref::softmax_backward(g, x, 2, 4, 3, log), finite_difference_grad(f, x, g)) <= 1e-6);
  }
}

TEST_CASE("softmax refuses a tensor without channels or of the wrong type") {
  REQUIRE_THROWS_WITH(ops::softmax(Tensor::zeros({4})), Catch::Matchers::Contains("(N, C, ...)"));
  REQUIRE_THROWS_WITH(ops::softmax(Tensor::zeros({1, 2, 2}, DType::I32)), Catch::Matchers::Contains("must be f32"));
  REQUIRE_THROWS_WITH(ops::softmax_backward(Tensor::zeros({1, 2, 2}), Tensor::zeros({1, 2, 3})),
                      Catch::Matchers::Contains("same shape"));
}

TEST_CASE("softmax over a batch larger than one binding runs in batch pieces") {
  Shape s{3, 13, 1024, 1000};  // 53 MB per sample, 160 MB in all
  Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), 99, -4, 4));
  Tensor y = ops::softmax(x);
  for (int64_t n = 0; n < 3; ++n) {
    auto whole = y.slice_rows(n, n + 1).to_vector<float>();
    auto alone = ops::softmax(x.slice_rows(n, n + 1)).to_vector<float>();
    CHECK(first_mismatch(whole, alone) == -1);
  }
}

TEST_CASE("softmax refuses more channels than llvmpipe's loop limit allows") {
  REQUIRE_THROWS_WITH(ops::softmax(Tensor::zeros({1, 6000, 1, 1})),
                      Catch::Matchers::Contains("softmax") && Catch::Matchers::Contains("loop limit"));
  CHECK(ops::softmax(Tensor::zeros({1, 2048, 1, 1})).numel() == 2048);  // HeatNet's widest feature map
}
