// Cross entropy (hard labels with ignore and weights, soft targets) and MSE, with gradients.
#include <catch2/catch.hpp>

#include <random>

#include "heatnet/ops/loss.hpp"
#include "support/op_check.hpp"
#include "support/reference_losses.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
std::vector<int32_t> random_labels(size_t n, int C, uint32_t seed, int ignore) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, C);  // C stands for the ignore index
  std::vector<int32_t> out(n);
  for (auto& l : out) {
    int v = d(rng);
    l = v == C ? ignore : v;
  }
  return out;
}
Tensor scalar(float v) { return Tensor::from<float>({1}, std::vector<float>{v}); }
}  // namespace

TEST_CASE("hard-label cross entropy: every normalisation, with and without weights") {
  // From {2, 5, 4, 6}: quads, with the logits kept in registers up to 12 (c12) and 16 channels
  // (c16), read again beyond.
  const Shape shapes[] = {{2, 5, 3, 7}, {1, 13, 9, 11}, {3, 2, 1, 5}, {2, 5, 4, 6}, {1, 9, 8, 12},
                          {2, 13, 2, 6}, {1, 16, 3, 4}, {1, 17, 4, 4}};
  uint32_t seed = 100;
  for (const Shape& s : shapes) {
    size_t N = size_t(s[0]), C = size_t(s[1]), inner = size_t(s[2] * s[3]);
    auto xv = random_floats(size_t(shape_numel(s)), seed++, -4, 4);
    auto lv = random_labels(N * inner, int(C), seed++, 255);
    auto wv = random_floats(N * inner, seed++, 0.1f, 1);
    Tensor x = Tensor::from<float>(s, xv), lab = Tensor::from<int32_t>({s[0], s[2], s[3]}, lv);
    Tensor w = Tensor::from<float>({s[0], s[2], s[3]}, wv);
    for (int mode = 0; mode < 3; ++mode)
      for (bool weighted : {false, true}) {
        INFO("shape " << shape_string(s) << " mode " << mode << " weighted " << weighted);
        ops::CrossEntropyOptions o;
        o.normalize = ops::CeNormalize(mode);
        Tensor ww = weighted ? w : Tensor();
        ref::Vec wd = weighted ? to_double(wv) : ref::Vec{};
        double want = ref::cross_entropy(to_double(xv), lv, wd, N, C, inner, 255, mode);
        CHECK(rel_l2(ops::cross_entropy(x, lab, o, ww).to_vector<float>(), {want}) <= 1e-5);
        Tensor gx = ops::cross_entropy_backward(scalar(0.7f), x, lab, o, ww);
        CHECK(rel_l2(gx.to_vector<float>(), ref::cross_entropy_backward(to_double(xv), lv, wd, N, C, inner, 255, mode, 0.7)) <= 1e-5);
      }
  }
}

TEST_CASE("cross entropy with a custom ignore index and all pixels ignored") {
  auto xv = random_floats(2 * 3 * 2 * 2, 3);
  std::vector<int32_t> lv{0, 1, 2, -100, 1, -100, 2, 0};
  Tensor x = Tensor::from<float>({2, 3, 2, 2}, xv), lab = Tensor::from<int32_t>({2, 2, 2}, lv);
  ops::CrossEntropyOptions o;
  o.ignore_index = -100;
  double want = ref::cross_entropy(to_double(xv), lv, {}, 2, 3, 4, -100, 0);
  CHECK(rel_l2(ops::cross_entropy(x, lab, o).to_vector<float>(), {want}) <= 1e-5);
  std::vector<int32_t> none(8, 255);
  CHECK(std::isnan(ops::cross_entropy(x, Tensor::from<int32_t>({2, 2, 2}, none)).to_vector<float>()[0]));
}

TEST_CASE("soft-target cross entropy and its gradient") {
  const Shape shapes[] = {{2, 5, 3, 7}, {1, 13, 4, 9}};
  uint32_t seed = 200;
  for (const Shape& s : shapes) {
    INFO("shape " << shape_string(s));
    size_t N = size_t(s[0]), C = size_t(s[1]), inner = size_t(s[2] * s[3]);
    auto xv = random_floats(size_t(shape_numel(s)), seed++, -4, 4);
    auto tl = random_floats(xv.size(), seed++, -2, 2);
    auto tv = ref::softmax(to_double(tl), N, C, inner, false);
    std::vector<float> tf(tv.begin(), tv.end());
    Tensor x = Tensor::from<float>(s, xv), t = Tensor::from<float>(s, tf);
    CHECK(rel_l2(ops::cross_entropy_soft(x, t).to_vector<float>(), {ref::cross_entropy_soft(to_double(xv), to_double(tf), N, C, inner)}) <= 1e-5);
    Tensor gx = ops::cross_entropy_soft_backward(scalar(1.3f), x, t);
    CHECK(rel_l2(gx.to_vector<float>(), ref::cross_entropy_soft_backward(to_double(xv), to_double(tf), N, C, inner, 1.3)) <= 1e-5);
  }
}

TEST_CASE("cross entropy reference gradients agree with finite differences") {
  size_t N = 2, C = 3, inner = 4;
  auto x = to_double(random_floats(N * C * inner, 9, -2, 2));
  auto lv = random_labels(N * inner, int(C), 10, 255);
  auto w = to_double(random_floats(N * inner, 11, 0.2f, 1));
  for (int mode = 0; mode < 3; ++mode) {
    auto f = [&](const ref::Vec& v) { return ref::Vec{ref::cross_entropy(v, lv, w, N, C, inner, 255, mode)}; };
    CHECK(rel_l2(ref::cross_entropy_backward(x, lv, w, N, C, inner, 255, mode, 1.0), finite_difference_grad(f, x, {1.0})) <= 1e-6);
  }
  auto t = ref::softmax(to_double(random_floats(x.size(), 12)), N, C, inner, false);
  auto fs = [&](const ref::Vec& v) { return ref::Vec{ref::cross_entropy_soft(v, t, N, C, inner)}; };
  CHECK(rel_l2(ref::cross_entropy_soft_backward(x, t, N, C, inner, 1.0), finite_difference_grad(fs, x, {1.0})) <= 1e-6);
}

TEST_CASE("mse against a tensor and a constant, with gradients") {
  for (int64_t n : {1, 37, 5000}) {
    INFO("n " << n);
    auto av = random_floats(size_t(n), uint32_t(n) + 1), bv = random_floats(size_t(n), uint32_t(n) + 2);
    Tensor a = Tensor::from<float>({n}, av), b = Tensor::from<float>({n}, bv);
    double want = 0, want_c = 0;
    std::vector<double> ga(static_cast<size_t>(n)), gc(static_cast<size_t>(n));
    for (size_t i = 0; i < size_t(n); ++i) {
      double d = double(av[i]) - bv[i], dc = double(av[i]) - 1.0;
      want += d * d / double(n);
      want_c += dc * dc / double(n);
      ga[i] = 2 * d / double(n) * 0.5;
      gc[i] = 2 * dc / double(n) * 0.5;
    }
    CHECK(rel_l2(ops::mse(a, b).to_vector<float>(), {want}) <= 1e-5);
    CHECK(rel_l2(ops::mse(a, 1.0f).to_vector<float>(), {want_c}) <= 1e-5);
    CHECK(rel_l2(ops::mse_backward(scalar(0.5f), a, b).to_vector<float>(), ga) <= 1e-5);
    CHECK(rel_l2(ops::mse_backward(scalar(0.5f), a, 1.0f).to_vector<float>(), gc) <= 1e-5);
  }
}

TEST_CASE("the mse gradient agrees with finite differences of the mse") {
  auto a = to_double(random_floats(9, 41)), b = to_double(random_floats(9, 42));
  auto f = [&](const ref::Vec& v) {
    double s = 0;
    for (size_t i = 0; i < v.size(); ++i) s += (v[i] - b[i]) * (v[i] - b[i]) / double(v.size());
    return ref::Vec{s};
  };
  ref::Vec g(a.size());
  for (size_t i = 0; i < a.size(); ++i) g[i] = 2 * (a[i] - b[i]) / double(a.size());  // the formula the test above uses
  CHECK(rel_l2(g, finite_difference_grad(f, a, {1.0})) <= 1e-6);
}

TEST_CASE("cross entropy gives the same bits on every run") {
  Shape s{2, 13, 31, 17};
  auto xv = random_floats(size_t(shape_numel(s)), 51, -4, 4);
  Tensor x = Tensor::from<float>(s, xv);
  Tensor lab = Tensor::from<int32_t>({2, 31, 17}, random_labels(2 * 31 * 17, 13, 52, 255));
  Tensor w = Tensor::from<float>({2, 31, 17}, random_floats(2 * 31 * 17, 53, 0, 1));
  float first = ops::cross_entropy(x, lab, {}, w).to_vector<float>()[0];
  for (int i = 0; i < 3; ++i) CHECK(ops::cross_entropy(x, lab, {}, w).to_vector<float>()[0] == first);
}

TEST_CASE("losses refuse mismatched shapes and types") {
  Tensor x = Tensor::zeros({2, 3, 4, 5});
  REQUIRE_THROWS_WITH(ops::cross_entropy(x, Tensor::zeros({2, 4, 4}, DType::I32)), Catch::Matchers::Contains("(N, H, W)"));
  REQUIRE_THROWS_WITH(ops::cross_entropy(x, Tensor::zeros({2, 4, 5})), Catch::Matchers::Contains("must be i32"));
  REQUIRE_THROWS_WITH(ops::mse(x, Tensor::zeros({2, 3})), Catch::Matchers::Contains("same shape"));
  REQUIRE_THROWS_WITH(ops::mse_backward(Tensor::zeros({2}), x, 0.0f), Catch::Matchers::Contains("one value"));
}

