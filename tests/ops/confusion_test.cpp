// Confusion matrix: exact counts with ignored and out-of-range pixels, and accumulation.
#include <catch2/catch.hpp>

#include <random>

#include "heatnet/ops/confusion.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

TEST_CASE("confusion_matrix counts label x prediction exactly") {
  const int K = 13;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> d(-1, K + 1);
  for (int64_t n : {1, 333, 70001}) {
    INFO("n " << n);
    std::vector<int32_t> p(static_cast<size_t>(n)), l(static_cast<size_t>(n));
    for (size_t i = 0; i < size_t(n); ++i) {
      p[i] = d(rng);
      int v = d(rng);
      l[i] = v == K + 1 ? 255 : v;
    }
    std::vector<int32_t> want(K * K, 0);
    for (size_t i = 0; i < size_t(n); ++i)
      if (l[i] >= 0 && l[i] < K && p[i] >= 0 && p[i] < K) ++want[size_t(l[i] * K + p[i])];
    Tensor pt = Tensor::from<int32_t>({n}, p), lt = Tensor::from<int32_t>({n}, l);
    Tensor m = ops::confusion_matrix(pt, lt, K);
    CHECK(first_mismatch(m.to_vector<int32_t>(), want) == -1);
    ops::confusion_accumulate(m, pt, lt);
    for (auto& v : want) v *= 2;
    CHECK(first_mismatch(m.to_vector<int32_t>(), want) == -1);
  }
}

TEST_CASE("confusion_matrix refuses mismatched inputs") {
  Tensor a = Tensor::zeros({4}, DType::I32), b = Tensor::zeros({5}, DType::I32);
  REQUIRE_THROWS_WITH(ops::confusion_matrix(a, b, 3), Catch::Matchers::Contains("same shape"));
  REQUIRE_THROWS_WITH(ops::confusion_accumulate(Tensor::zeros({3, 2}, DType::I32), a, a), Catch::Matchers::Contains("(K, K)"));
}
