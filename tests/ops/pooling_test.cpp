// Max pooling (general geometry, ties, -inf padding) and adaptive average pooling, forward
// and backward, against the double reference; reference gradients against finite differences.
#include <catch2/catch.hpp>

#include <cmath>

#include "heatnet/error.hpp"
#include "heatnet/ops/pooling.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/reference_nn.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {

ref::PoolGeom geom(const Shape& s, const ops::Pool2d& p) {
  return {int(s[2]), int(s[3]), int(p.kernel_h), int(p.kernel_w), int(p.stride_h), int(p.stride_w),
          int(p.pad_h), int(p.pad_w), int(p.dilation_h), int(p.dilation_w)};
}

// `ties`: small integers, so many windows hold several equal maxima.
void check_max_pool(const Shape& shape, const ops::Pool2d& p, uint32_t seed, bool ties = false) {
  auto x = random_floats(size_t(shape_numel(shape)), seed);
  if (ties)
    for (auto& v : x) v = std::floor(v * 2.0f);
  const int planes = int(shape[0] * shape[1]);
  ref::PoolGeom g = geom(shape, p);
  Tensor tx = Tensor::from(shape, x);
  ops::MaxPoolResult r = ops::max_pool2d(tx, p);
  REQUIRE(r.output.shape() == Shape{shape[0], shape[1], g.OH(), g.OW()});
  auto want = ref::maxpool(to_double(x), planes, g);
  INFO("shape " << shape_string(shape) << " kernel " << p.kernel_h << "x" << p.kernel_w);
  CHECK(rel_l2(r.output.to_vector<float>(), want.y) == 0.0);
  CHECK(first_mismatch(r.indices.to_vector<int32_t>(), want.idx) == -1);
  auto dy = random_floats(want.y.size(), seed + 1);
  Tensor dx = ops::max_pool2d_backward(Tensor::from(r.output.shape(), dy), r.indices, shape, p);
  CHECK(rel_l2(dx.to_vector<float>(), ref::maxpool_backward(to_double(dy), want.idx, planes, g)) <= 1e-6);
}

void check_adaptive(const Shape& shape, int oh, int ow, uint32_t seed) {
  const int planes = int(shape[0] * shape[1]), H = int(shape[2]), W = int(shape[3]);
  auto x = random_floats(size_t(shape_numel(shape)), seed);
  auto dy = random_floats(size_t(planes * oh * ow), seed + 1);
  Tensor y = ops::adaptive_avg_pool2d(Tensor::from(shape, x), oh, ow);
  REQUIRE(y.shape() == Shape{shape[0], shape[1], oh, ow});
  Tensor dx = ops::adaptive_avg_pool2d_backward(Tensor::from(y.shape(), dy), shape);
  INFO("shape " << shape_string(shape) << " -> " << oh << "x" << ow);
  CHECK(rel_l2(y.to_vector<float>(), ref::adaptive_avg(to_double(x), planes, H, W, oh, ow)) <= 1e-6);
  CHECK(rel_l2(dx.to_vector<float>(), ref::adaptive_avg_backward(to_double(dy), planes, H, W, oh, ow)) <= 1e-6);
}

}  // namespace

TEST_CASE("max_pool2d 3x3 stride 2 pad 1 (the ResNet stem) forward and backward") {
  check_max_pool({2, 3, 9, 11}, ops::Pool2d::square(3, 2, 1), 1);
  check_max_pool({1, 2, 8, 8}, ops::Pool2d::square(3, 2, 1), 2);
  check_max_pool({1, 1, 1, 1}, ops::Pool2d::square(3, 2, 1), 3);
  check_max_pool({1, 2, 5, 150}, ops::Pool2d::square(3, 2, 1), 4);  // more than one group of columns
  // Widths that are multiples of 8 take the vec4 stem kernels (even and odd heights, 1 row).
  check_max_pool({2, 3, 10, 16}, ops::Pool2d::square(3, 2, 1), 5);
  check_max_pool({1, 2, 7, 24}, ops::Pool2d::square(3, 2, 1), 6);
  check_max_pool({1, 1, 1, 8}, ops::Pool2d::square(3, 2, 1), 7);
  check_max_pool({1, 2, 4, 1032}, ops::Pool2d::square(3, 2, 1), 8);
}

TEST_CASE("max_pool2d with general kernel, stride, padding and dilation") {
  check_max_pool({2, 2, 5, 7}, ops::Pool2d::square(2, 2), 11);
  check_max_pool({2, 3, 10, 9}, ops::Pool2d{3, 2, 1, 3, 1, 1, 2, 1}, 12);
  check_max_pool({1, 2, 12, 13}, ops::Pool2d{5, 3, 2, 2, 2, 0, 1, 3}, 13);
  check_max_pool({3, 1, 6, 5}, ops::Pool2d::square(1, 1), 14);
}

TEST_CASE("max_pool2d ties keep the first maximum and backward routes to it") {
  check_max_pool({2, 3, 9, 11}, ops::Pool2d::square(3, 2, 1), 21, true);
  check_max_pool({2, 3, 9, 16}, ops::Pool2d::square(3, 2, 1), 23, true);
  check_max_pool({1, 2, 7, 8}, ops::Pool2d{2, 3, 1, 2, 0, 1, 1, 1}, 22, true);
}

TEST_CASE("max_pool2d padding is -inf, so all-negative borders keep their own values") {
  std::vector<float> x(16, -5.0f);
  x[5] = -7.0f;
  auto r = ops::max_pool2d(Tensor::from({1, 1, 4, 4}, x), ops::Pool2d::square(3, 2, 1));
  for (float v : r.output.to_vector<float>()) CHECK(v == -5.0f);
  std::vector<float> wide(32, -5.0f);  // the stem kernel's path
  wide[9] = -7.0f;
  auto rw = ops::max_pool2d(Tensor::from({1, 1, 4, 8}, wide), ops::Pool2d::square(3, 2, 1));
  for (float v : rw.output.to_vector<float>()) CHECK(v == -5.0f);
}

TEST_CASE("max_pool2d propagates NaN and routes its gradient to the NaN") {
  std::vector<float> x{1, 2, 3, 4, NAN, 6, 7, 8, 9};  // the centre is in every 2x2 window
  auto r = ops::max_pool2d(Tensor::from({1, 1, 3, 3}, x), ops::Pool2d::square(2, 1));
  auto y = r.output.to_vector<float>();
  auto idx = r.indices.to_vector<int32_t>();
  CHECK(std::isnan(y[0]));
  CHECK(std::isnan(y[1]));
  CHECK(std::isnan(y[2]));
  CHECK(std::isnan(y[3]));
  CHECK(idx == std::vector<int32_t>{4, 4, 4, 4});
  auto dx = ops::max_pool2d_backward(Tensor::from({1, 1, 2, 2}, std::vector<float>{1, 2, 3, 4}), r.indices, {1, 1, 3, 3},
                                     ops::Pool2d::square(2, 1))
                .to_vector<float>();
  CHECK(dx == std::vector<float>{0, 0, 0, 0, 10, 0, 0, 0, 0});
}

TEST_CASE("adaptive_avg_pool2d with PyTorch's bins, forward and backward") {
  for (int o : {1, 2, 3, 6}) check_adaptive({2, 3, 13, 17}, o, o, uint32_t(o));
  check_adaptive({1, 2, 3, 4}, 5, 7, 31);   // more bins than inputs: overlapping bins
  check_adaptive({2, 1, 10, 9}, 7, 4, 32);
  check_adaptive({1, 3, 8, 8}, 8, 8, 33);  // identity
  // Widths that are multiples of 4 take the vec4 kernel: bins that start and end inside a vec4.
  for (int o : {1, 2, 3, 6}) check_adaptive({2, 3, 12, 20}, o, o, uint32_t(40 + o));
  check_adaptive({1, 2, 5, 8}, 7, 3, 45);
  check_adaptive({2, 2, 16, 4}, 3, 5, 46);  // more column bins than inputs
}

TEST_CASE("pooling runs in plane chunks") {
  SmallChunks small(256);
  check_max_pool({3, 4, 9, 11}, ops::Pool2d::square(3, 2, 1), 41);
  check_max_pool({3, 4, 9, 16}, ops::Pool2d::square(3, 2, 1), 43);
  check_adaptive({3, 4, 9, 11}, 3, 2, 42);
  check_adaptive({3, 4, 9, 12}, 3, 2, 44);  // the vec4 kernel over plane chunks
}

TEST_CASE("the pooling reference gradients agree with finite differences") {
  ref::PoolGeom g{7, 6, 3, 2, 2, 1, 1, 1, 1, 2};
  const int planes = 2;
  auto x = to_double(random_floats(size_t(planes * 7 * 6), 51));
  auto dy = to_double(random_floats(size_t(planes * g.OH() * g.OW()), 52));
  auto idx = ref::maxpool(x, planes, g).idx;
  auto fm = finite_difference_grad([&](const ref::Vec& v) { return ref::maxpool(v, planes, g).y; }, x, dy);
  CHECK(rel_l2(ref::maxpool_backward(dy, idx, planes, g), fm) <= 1e-6);
  auto da = to_double(random_floats(size_t(planes * 4 * 5), 53));
  auto fa = finite_difference_grad([&](const ref::Vec& v) { return ref::adaptive_avg(v, planes, 7, 6, 4, 5); }, x, da);
  CHECK(rel_l2(ref::adaptive_avg_backward(da, planes, 7, 6, 4, 5), fa) <= 1e-6);
}

TEST_CASE("pooling validates its arguments") {
  Tensor x = Tensor::zeros({1, 2, 5, 5});
  CHECK_THROWS_WITH(ops::max_pool2d(x, ops::Pool2d::square(3, 1, 2)), Catch::Contains("padding"));
  CHECK_THROWS_WITH(ops::max_pool2d(x, ops::Pool2d::square(7, 1)), Catch::Contains("smaller"));
  CHECK_THROWS_AS(ops::max_pool2d(Tensor::zeros({2, 5, 5}), ops::Pool2d::square(2, 2)), Error);
  CHECK_THROWS_AS(ops::adaptive_avg_pool2d(x, 0, 2), Error);
  auto r = ops::max_pool2d(x, ops::Pool2d::square(2, 2));
  CHECK_THROWS_AS(ops::max_pool2d_backward(r.output, r.indices, {1, 2, 7, 7}, ops::Pool2d::square(2, 2)), Error);
}

// llvmpipe ends an invocation's loops after 65,535 iterations: one output summing a 300x300
// window (90,300 trips) was silently cut short.
TEST_CASE("adaptive_avg_pool2d refuses a window beyond llvmpipe's loop limit") {
  REQUIRE_THROWS_WITH(ops::adaptive_avg_pool2d(Tensor::zeros({1, 1, 300, 300}), 1, 1),
                      Catch::Matchers::Contains("adaptive_avg_pool2d") && Catch::Matchers::Contains("loop limit"));
  REQUIRE_THROWS_WITH(ops::adaptive_avg_pool2d_backward(Tensor::zeros({1, 1, 300, 300}), {1, 1, 1, 1}),
                      Catch::Matchers::Contains("adaptive_avg_pool2d_backward") && Catch::Matchers::Contains("loop limit"));
  // Global pooling of a 1/8 feature map of 650x1920 (82x240) still runs.
  CHECK(ops::adaptive_avg_pool2d(Tensor::full({1, 2, 82, 240}, 1.5f), 1, 1).to_vector<float>()[1] == Approx(1.5));
}
