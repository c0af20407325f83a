// Batch norm (training and inference) and its backward against the double reference; the
// reference gradients against finite differences of the reference forward.
#include <catch2/catch.hpp>

#include "heatnet/error.hpp"
#include "heatnet/ops/batchnorm.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/reference_nn.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {

struct Case {
  Shape shape;
  float offset;  // added to x: the variance pass must stay accurate when |mean| >> std
};

void check_train(const Shape& shape, float offset, uint32_t seed, bool affine = true) {
  const int n = int(shape[0]), c = int(shape[1]), inner = int(shape_numel(shape) / (shape[0] * shape[1]));
  auto x = random_floats(size_t(shape_numel(shape)), seed, offset - 1.0f, offset + 1.0f);
  auto w = random_floats(size_t(c), seed + 1, 0.5f, 1.5f), b = random_floats(size_t(c), seed + 2);
  auto rm = random_floats(size_t(c), seed + 3), rv = random_floats(size_t(c), seed + 4, 0.5f, 2.0f);
  Tensor tw = affine ? Tensor::from({c}, w) : Tensor(), tb = affine ? Tensor::from({c}, b) : Tensor();
  Tensor trm = Tensor::from({c}, rm), trv = Tensor::from({c}, rv);
  ops::BatchNormResult r = ops::batch_norm_train(Tensor::from(shape, x), tw, tb, trm, trv, 0.1f, 1e-5f);

  ref::Vec wd = affine ? to_double(w) : ref::Vec(size_t(c), 1.0), bd = affine ? to_double(b) : ref::Vec(size_t(c), 0.0);
  auto s = ref::bn_stats(to_double(x), n, c, inner, 1e-5);
  auto y = ref::bn_apply(to_double(x), n, c, inner, s.mean, s.invstd, wd, bd);
  ref::Vec want_rm(static_cast<size_t>(c)), want_rv(static_cast<size_t>(c));
  const double m = double(n) * inner;
  for (int k = 0; k < c; ++k) {
    want_rm[k] = 0.9 * rm[k] + 0.1 * s.mean[k];
    want_rv[k] = 0.9 * rv[k] + 0.1 * s.var[k] * m / (m - 1);
  }
  INFO("shape " << shape_string(shape) << " offset " << offset);
  CHECK(rel_l2(r.output.to_vector<float>(), y) <= 1e-5);
  CHECK(rel_l2(r.saved_mean.to_vector<float>(), s.mean) <= 1e-5);
  CHECK(rel_l2(r.saved_invstd.to_vector<float>(), s.invstd) <= 1e-5);
  CHECK(rel_l2(trm.to_vector<float>(), want_rm) <= 1e-5);
  CHECK(rel_l2(trv.to_vector<float>(), want_rv) <= 1e-5);
}

void check_backward(const Shape& shape, uint32_t seed) {
  const int n = int(shape[0]), c = int(shape[1]), inner = int(shape_numel(shape) / (shape[0] * shape[1]));
  auto x = random_floats(size_t(shape_numel(shape)), seed, -2.0f, 1.0f);
  auto dy = random_floats(x.size(), seed + 1);
  auto w = random_floats(size_t(c), seed + 2, 0.5f, 1.5f), b = random_floats(size_t(c), seed + 3);
  Tensor tx = Tensor::from(shape, x), tw = Tensor::from({c}, w);
  auto r = ops::batch_norm_train(tx, tw, Tensor::from({c}, b), {}, {}, 0.1f, 1e-5f);
  auto g = ops::batch_norm_backward(Tensor::from(shape, dy), tx, tw, r.saved_mean, r.saved_invstd);
  auto want = ref::bn_backward(to_double(dy), to_double(x), n, c, inner, to_double(w), 1e-5);
  INFO("shape " << shape_string(shape));
  CHECK(rel_l2(g.grad_input.to_vector<float>(), want.dx) <= 1e-5);
  CHECK(rel_l2(g.grad_weight.to_vector<float>(), want.dw) <= 1e-5);
  CHECK(rel_l2(g.grad_bias.to_vector<float>(), want.db) <= 1e-5);
}

}  // namespace

TEST_CASE("batch_norm_train matches the reference and updates running statistics") {
  check_train({2, 3, 5, 7}, 0.0f, 1);
  check_train({4, 1, 3, 3}, 0.5f, 2);
  check_train({1, 5, 9, 11}, 10.0f, 3);
  check_train({3, 2}, 0.0f, 4);       // [N, C]: BatchNorm1d layout
  check_train({2, 4, 6, 5}, 0.0f, 5, false);  // affine=false
  check_train({2, 3, 4, 6}, 0.0f, 6);         // inner 24: the VEC4 kernels
  check_train({2, 3, 64, 64}, 2.0f, 7);       // inner 4096: a group's channel (the _group kernels)
  check_train({1, 2, 32, 256}, 0.0f, 8);
}

TEST_CASE("batch_norm_train without running statistics leaves nothing to update") {
  auto x = random_floats(2 * 3 * 4 * 4, 9);
  auto r = ops::batch_norm_train(Tensor::from({2, 3, 4, 4}, x), {}, {}, {}, {});
  auto s = ref::bn_stats(to_double(x), 2, 3, 16, 1e-5);
  CHECK(rel_l2(r.output.to_vector<float>(),
               ref::bn_apply(to_double(x), 2, 3, 16, s.mean, s.invstd, ref::Vec(3, 1.0), ref::Vec(3, 0.0))) <= 1e-5);
}

TEST_CASE("batch_norm_eval normalises with the running statistics") {
  for (Shape shape : {Shape{2, 3, 5, 7}, Shape{1, 7, 1, 1}, Shape{3, 4, 9}}) {
    const int n = int(shape[0]), c = int(shape[1]), inner = int(shape_numel(shape) / (n * c));
    auto x = random_floats(size_t(shape_numel(shape)), uint32_t(c));
    auto w = random_floats(size_t(c), 11), b = random_floats(size_t(c), 12);
    auto rm = random_floats(size_t(c), 13), rv = random_floats(size_t(c), 14, 0.1f, 3.0f);
    Tensor y = ops::batch_norm_eval(Tensor::from(shape, x), Tensor::from({c}, w), Tensor::from({c}, b),
                                    Tensor::from({c}, rm), Tensor::from({c}, rv), 1e-5f);
    ref::Vec invstd(static_cast<size_t>(c));
    for (int k = 0; k < c; ++k) invstd[k] = 1.0 / std::sqrt(double(rv[k]) + 1e-5);
    INFO("shape " << shape_string(shape));
    CHECK(rel_l2(y.to_vector<float>(), ref::bn_apply(to_double(x), n, c, inner, to_double(rm), invstd, to_double(w),
                                                     to_double(b))) <= 1e-5);
  }
}

TEST_CASE("batch_norm_backward matches the reference") {
  check_backward({2, 3, 5, 7}, 21);
  check_backward({5, 2, 3, 1}, 22);
  check_backward({1, 4, 13, 9}, 23);
  check_backward({6, 3}, 24);
  check_backward({2, 3, 4, 6}, 25);  // VEC4
  check_backward({2, 3, 64, 64}, 26);  // the _group kernel
}

TEST_CASE("batch norm runs in sample chunks and element chunks") {
  SmallChunks small(2048);
  check_train({7, 3, 9, 11}, 1.0f, 31);  // 297 elements a sample: 6 samples a chunk
  check_backward({7, 3, 9, 11}, 32);
  check_train({6, 2, 8, 8}, 0.0f, 33);
  check_backward({6, 2, 8, 8}, 34);
}

TEST_CASE("batch norm's group-channel kernels run in element chunks") {
  SmallChunks small(4096);  // chunks of 4096 elements: one 64 x 64 plane each
  check_train({3, 2, 64, 64}, 0.5f, 35);
  check_backward({3, 2, 64, 64}, 36);
}

TEST_CASE("the batch norm reference gradients agree with finite differences") {
  const int n = 2, c = 3, inner = 5;
  auto x = to_double(random_floats(n * c * inner, 41, -1.0f, 2.0f));
  auto w = to_double(random_floats(c, 42, 0.5f, 1.5f)), b = to_double(random_floats(c, 43));
  auto dy = to_double(random_floats(n * c * inner, 44));
  auto g = ref::bn_backward(dy, x, n, c, inner, w, 1e-5);
  auto fx = finite_difference_grad([&](const ref::Vec& v) { return ref::bn_train(v, n, c, inner, w, b, 1e-5); }, x, dy);
  auto fw = finite_difference_grad([&](const ref::Vec& v) { return ref::bn_train(x, n, c, inner, v, b, 1e-5); }, w, dy);
  auto fb = finite_difference_grad([&](const ref::Vec& v) { return ref::bn_train(x, n, c, inner, w, v, 1e-5); }, b, dy);
  CHECK(rel_l2(g.dx, fx) <= 1e-6);
  CHECK(rel_l2(g.dw, fw) <= 1e-6);
  CHECK(rel_l2(g.db, fb) <= 1e-6);
}

TEST_CASE("batch norm validates its arguments") {
  Tensor x = Tensor::zeros({2, 3, 4, 4});
  CHECK_THROWS_WITH(ops::batch_norm_train(Tensor::zeros({1, 3, 1, 1}), {}, {}, {}, {}),
                    Catch::Contains("more than 1 value per channel"));
  CHECK_THROWS_WITH(ops::batch_norm_train(x, Tensor::zeros({4}), {}, {}, {}), Catch::Contains("weight"));
  CHECK_THROWS_AS(ops::batch_norm_eval(x, {}, {}, Tensor::zeros({3}), Tensor::zeros({2})), Error);
  CHECK_THROWS_AS(ops::batch_norm_backward(Tensor::zeros({2, 3, 4}), x, {}, Tensor::zeros({3}), Tensor::zeros({3})),
                  Error);
}

TEST_CASE("batch_norm_eval_backward treats the running statistics as constants") {
  for (Shape shape : {Shape{2, 3, 5, 7}, Shape{3, 4, 4, 2}}) {
    const int n = int(shape[0]), c = int(shape[1]), inner = int(shape_numel(shape) / (n * c));
    auto x = to_double(random_floats(size_t(shape_numel(shape)), 71));
    auto dy = to_double(random_floats(x.size(), 72, 0.1f, 1.0f));
    auto w = to_double(random_floats(size_t(c), 73, 0.5f, 1.5f)), b = to_double(random_floats(size_t(c), 74));
    auto rm = to_double(random_floats(size_t(c), 75)), rv = to_double(random_floats(size_t(c), 76, 0.5f, 2.0f));
    ref::Vec invstd(static_cast<size_t>(c));
    for (int k = 0; k < c; ++k) invstd[k] = 1.0 / std::sqrt(rv[k] + 1e-5);
    auto f = [&](const ref::Vec& xv, const ref::Vec& wv) { return ref::bn_apply(xv, n, c, inner, rm, invstd, wv, b); };
    auto want_dx = finite_difference_grad([&](const ref::Vec& v) { return f(v, w); }, x, dy);
    auto want_dw = finite_difference_grad([&](const ref::Vec& v) { return f(x, v); }, w, dy);
    ref::Vec want_db(static_cast<size_t>(c), 0.0);
    for (size_t i = 0; i < dy.size(); ++i) want_db[(i / inner) % c] += dy[i];
    auto fl = [](const ref::Vec& v) { return std::vector<float>(v.begin(), v.end()); };
    auto g = ops::batch_norm_eval_backward(Tensor::from(shape, fl(dy)), Tensor::from(shape, fl(x)), Tensor::from({c}, fl(w)),
                                           Tensor::from({c}, fl(rm)), Tensor::from({c}, fl(rv)), 1e-5f);
    INFO("shape " << shape_string(shape));
    CHECK(rel_l2(g.grad_input.to_vector<float>(), want_dx) <= 1e-5);
    CHECK(rel_l2(g.grad_weight.to_vector<float>(), want_dw) <= 1e-5);
    CHECK(rel_l2(g.grad_bias.to_vector<float>(), want_db) <= 1e-5);
  }
}

TEST_CASE("batch norm statistics run in plane chunks when one sample exceeds a window") {
  SmallChunks small(256);  // a sample of [5, 8, 9] is 360 elements; a plane 72
  check_train({2, 5, 8, 9}, 0.0f, 81);
  check_backward({2, 5, 8, 9}, 82);
}
