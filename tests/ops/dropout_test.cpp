// Dropout2d: exact mask and scale against the host mirror of the shader's hash, keep-rate
// statistics, seed behaviour, eval identity, and a backward that reuses the forward mask.
#include <catch2/catch.hpp>

#include <cmath>

#include "heatnet/error.hpp"
#include "heatnet/ops/dropout.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {

std::vector<float> host_dropout(const std::vector<float>& x, int64_t planes, int64_t inner, float p, uint64_t seed) {
  std::vector<float> out(x.size());
  const float scale = p < 1.0f ? 1.0f / (1.0f - p) : 0.0f;
  for (int64_t q = 0; q < planes; ++q) {
    bool keep = ops::dropout2d_keeps(seed, uint64_t(q), p);
    for (int64_t j = 0; j < inner; ++j) out[q * inner + j] = keep ? x[q * inner + j] * scale : 0.0f;
  }
  return out;
}

void check(const Shape& shape, float p, uint64_t seed) {
  const int64_t planes = shape[0] * shape[1], inner = shape_numel(shape) / planes;
  auto x = random_floats(size_t(shape_numel(shape)), uint32_t(seed));
  auto dy = random_floats(x.size(), uint32_t(seed + 1));
  Tensor y = ops::dropout2d(Tensor::from(shape, x), p, seed, true);
  Tensor dx = ops::dropout2d_backward(Tensor::from(shape, dy), p, seed);
  INFO("shape " << shape_string(shape) << " p " << p << " seed " << seed);
  CHECK(first_mismatch(y.to_vector<float>(), host_dropout(x, planes, inner, p, seed)) == -1);
  CHECK(first_mismatch(dx.to_vector<float>(), host_dropout(dy, planes, inner, p, seed)) == -1);
}

}  // namespace

TEST_CASE("dropout2d zeroes whole channels and scales the rest by 1/(1-p)") {
  check({4, 8, 5, 7}, 0.3f, 1);
  check({2, 3}, 0.5f, 0x123456789abcdefULL);
  check({3, 5, 1, 1}, 0.15f, 7);
  check({2, 3, 4, 4}, 0.3f, 8);  // inner 16: the VEC4 kernel
  check({2, 4, 3, 3}, 0.0f, 9);  // keeps everything
  check({2, 4, 3, 3}, 1.0f, 9);  // drops everything
}

TEST_CASE("dropout2d keeps about 1 - p of the channels, and the seed picks which") {
  const int64_t planes = 64 * 64;
  int kept = 0, same = 0;
  for (int64_t q = 0; q < planes; ++q) {
    kept += ops::dropout2d_keeps(5, uint64_t(q), 0.3f);
    same += ops::dropout2d_keeps(5, uint64_t(q), 0.3f) == ops::dropout2d_keeps(6, uint64_t(q), 0.3f);
  }
  const double rate = double(kept) / double(planes);
  CHECK(std::abs(rate - 0.7) < 0.03);                        // > 4 standard deviations
  CHECK(std::abs(double(same) / double(planes) - 0.58) < 0.04);  // independent masks agree 0.7^2 + 0.3^2
  // The GPU mask agrees with the host mirror on this many planes too.
  check({64, 64, 1, 1}, 0.3f, 5);
}

TEST_CASE("dropout2d in eval mode is the identity") {
  auto x = random_floats(2 * 3 * 4 * 5, 11);
  Tensor y = ops::dropout2d(Tensor::from({2, 3, 4, 5}, x), 0.5f, 3, false);
  CHECK(first_mismatch(y.to_vector<float>(), x) == -1);
}

TEST_CASE("dropout2d runs in element chunks") {
  SmallChunks small(1024);
  check({5, 6, 7, 9}, 0.4f, 21);
  check({4, 6, 8, 8}, 0.4f, 22);
}

TEST_CASE("dropout2d validates its arguments") {
  CHECK_THROWS_WITH(ops::dropout2d(Tensor::zeros({2, 3, 4}), 1.5f, 1), Catch::Contains("[0, 1]"));
  CHECK_THROWS_AS(ops::dropout2d(Tensor::zeros({4}), 0.5f, 1), Error);
}
