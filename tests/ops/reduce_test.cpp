// Deterministic reductions: values against a double sum, and identical bits on every run.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>

#include "heatnet/ops/reduce.hpp"
#include "support/op_check.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
double ref_sum(const std::vector<float>& v, bool square) {
  double s = 0;
  for (float x : v) s += square ? double(x) * x : x;
  return s;
}
// The flat sum's order in float: groups of 2048 consecutive values, each as 256 strands of 8
// (strand l: elements l, l + 256, ...) folded pairwise (t += t + 128, ... + 1), repeated per
// level. Training trajectories (the tiny demo's) depend on these bits.
float tree_sum(std::vector<float> v) {
  while (true) {
    std::vector<float> next;
    for (size_t g = 0; g < v.size(); g += 2048) {
      float a[256];
      for (size_t l = 0; l < 256; ++l) {
        a[l] = 0.0f;
        for (size_t k = 0; k < 8; ++k)
          if (g + k * 256 + l < v.size()) a[l] += v[g + k * 256 + l];
      }
      for (size_t stride = 128; stride > 0; stride >>= 1)
        for (size_t t = 0; t < stride; ++t) a[t] += a[t + stride];
      next.push_back(a[0]);
    }
    if (next.size() == 1) return next[0];
    v = std::move(next);
  }
}
}  // namespace

TEST_CASE("the flat sum keeps its fixed tree order to the bit") {
  for (int64_t n : {5, 2048, 4101, 6149, 16384, 300001}) {  // 0, 1, 2, 3, 8, 146 whole groups (4 a lane)
    INFO("n " << n);
    auto v = random_floats(size_t(n), uint32_t(n) + 3, -1, 2);
    float got = ops::sum(Tensor::from<float>({n}, v)).to_vector<float>()[0];
    CHECK(std::bit_cast<uint32_t>(got) == std::bit_cast<uint32_t>(tree_sum(v)));
  }
}

TEST_CASE("sum, mean and sum_squares over the whole tensor") {
  for (int64_t n : {1, 7, 255, 2048, 2049, 100003, 600000}) {
    INFO("n " << n);
    auto v = random_floats(size_t(n), uint32_t(n), -1, 2);
    Tensor x = Tensor::from<float>({n}, v);
    CHECK(rel_l2(ops::sum(x).to_vector<float>(), {ref_sum(v, false)}) <= 1e-5);
    CHECK(rel_l2(ops::mean(x).to_vector<float>(), {ref_sum(v, false) / double(n)}) <= 1e-5);
    CHECK(rel_l2(ops::sum_squares(x).to_vector<float>(), {ref_sum(v, true)}) <= 1e-5);
  }
}

TEST_CASE("reductions give the same bits on every run") {
  auto v = random_floats(300001, 5, -1, 1);
  Tensor x = Tensor::from<float>({300001}, v);
  float first = ops::sum(x).to_vector<float>()[0];
  for (int i = 0; i < 3; ++i) CHECK(std::bit_cast<uint32_t>(ops::sum(x).to_vector<float>()[0]) == std::bit_cast<uint32_t>(first));
}

TEST_CASE("reductions over the batch dimension") {
  const Shape shapes[] = {{1, 5}, {4, 3, 7}, {9, 2, 3, 5}};
  uint32_t seed = 30;
  for (const Shape& s : shapes) {
    INFO("shape " << shape_string(s));
    auto v = random_floats(size_t(shape_numel(s)), seed++);
    Tensor x = Tensor::from<float>(s, v);
    size_t N = size_t(s[0]), inner = v.size() / N;
    std::vector<double> want_sum(inner, 0), want_sq(inner, 0), want_mean(inner);
    for (size_t n = 0; n < N; ++n)
      for (size_t j = 0; j < inner; ++j) {
        want_sum[j] += v[n * inner + j];
        want_sq[j] += double(v[n * inner + j]) * v[n * inner + j];
      }
    for (size_t j = 0; j < inner; ++j) want_mean[j] = want_sum[j] / double(N);
    Tensor sb = ops::sum_batch(x);
    CHECK(sb.shape() == Shape(s.begin() + 1, s.end()));
    CHECK(rel_l2(sb.to_vector<float>(), want_sum) <= 1e-5);
    CHECK(rel_l2(ops::mean_batch(x).to_vector<float>(), want_mean) <= 1e-5);
    CHECK(rel_l2(ops::sum_squares_batch(x).to_vector<float>(), want_sq) <= 1e-5);
  }
}

TEST_CASE("empty reductions: sum 0, mean NaN") {
  Tensor e = Tensor::zeros({0, 3});
  CHECK(ops::sum(e).to_vector<float>()[0] == 0.0f);
  CHECK(std::isnan(ops::mean(e).to_vector<float>()[0]));
  REQUIRE_THROWS_WITH(ops::sum(Tensor::zeros({3}, DType::I32)), Catch::Matchers::Contains("must be f32"));
}

TEST_CASE("a tensor larger than one binding is reduced in pieces with the same tree") {
  const int64_t n = (int64_t(1) << 25) + 4099;  // 128 MiB of floats and a ragged tail
  std::vector<float> v(static_cast<size_t>(n));
  for (size_t i = 0; i < v.size(); ++i) v[i] = float((i * 2654435761u) % 1000) / 1000.0f;
  Tensor x = Tensor::from<float>({n}, v);
  double want = 0;
  for (float f : v) want += f;
  CHECK(rel_l2(ops::sum(x).to_vector<float>(), {want}) <= 1e-5);
  Tensor rows = x.slice_rows(0, (int64_t(1) << 25) + 4096).reshape({4, -1});
  // Over the batch: 4 rows of 32 MiB make two pieces; check the last columns, which every
  // piece writes.
  auto sb = ops::sum_batch(rows).to_vector<float>(), sq = ops::sum_squares_batch(rows).to_vector<float>();
  size_t cols = size_t(rows.dim(1));
  std::vector<double> want_sum, want_sq;
  std::vector<float> got_sum, got_sq;
  for (size_t j = cols - 1000; j < cols; ++j) {
    double a = 0, b = 0;
    for (size_t r = 0; r < 4; ++r) {
      a += v[r * cols + j];
      b += double(v[r * cols + j]) * v[r * cols + j];
    }
    want_sum.push_back(a);
    want_sq.push_back(b);
    got_sum.push_back(sb[j]);
    got_sq.push_back(sq[j]);
  }
  CHECK(rel_l2(got_sum, want_sum) <= 1e-5);
  CHECK(rel_l2(got_sq, want_sq) <= 1e-5);
}
