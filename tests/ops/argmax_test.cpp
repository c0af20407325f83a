// argmax over channels (exact, first index on ties) with the max softmax probability.
#include <catch2/catch.hpp>

#include <cmath>

#include "heatnet/ops/argmax.hpp"
#include "support/op_check.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

TEST_CASE("argmax_confidence matches the reference, ties included") {
  const Shape shapes[] = {{2, 13, 5, 7}, {1, 1, 3, 3}, {3, 4, 9, 1}};
  uint32_t seed = 40;
  for (const Shape& s : shapes)
    for (bool quantised : {false, true}) {
      INFO("shape " << shape_string(s) << " quantised " << quantised);
      auto xv = random_floats(size_t(shape_numel(s)), seed++, -3, 3);
      if (quantised)  // few distinct values: many ties
        for (float& v : xv) v = std::round(v);
      Tensor x = Tensor::from<float>(s, xv);
      auto r = ops::argmax_confidence(x);
      size_t N = size_t(s[0]), C = size_t(s[1]), inner = size_t(s[2] * s[3]);
      std::vector<int32_t> want_l(N * inner);
      std::vector<double> want_p(N * inner);
      for (size_t pix = 0; pix < N * inner; ++pix) {
        size_t base = (pix / inner) * C * inner + pix % inner;
        int32_t best = 0;
        for (size_t c = 1; c < C; ++c)
          if (xv[base + c * inner] > xv[base + size_t(best) * inner]) best = int32_t(c);
        double m = xv[base + size_t(best) * inner], z = 0;
        for (size_t c = 0; c < C; ++c) z += std::exp(double(xv[base + c * inner]) - m);
        want_l[pix] = best;
        want_p[pix] = 1.0 / z;
      }
      CHECK(r.labels.shape() == Shape{s[0], s[2], s[3]});
      CHECK(first_mismatch(r.labels.to_vector<int32_t>(), want_l) == -1);
      CHECK(rel_l2(r.confidence.to_vector<float>(), want_p) <= 1e-5);
    }
}

TEST_CASE("argmax_confidence takes the first NaN as the maximum, as torch.argmax") {
  // (N=1, C=4, H=1, W=3), x[c * 3 + w]: pixel 0 has a NaN at channel 2, pixel 1 at 0 and 3,
  // pixel 2 none (maximum at channel 1).
  std::vector<float> x{0.5f, NAN, 0.1f, 1.0f, 0.2f, 2.0f, NAN, 3.0f, 0.0f, 4.0f, NAN, 1.0f};
  auto r = ops::argmax_confidence(Tensor::from<float>({1, 4, 1, 3}, x));
  CHECK(r.labels.to_vector<int32_t>() == std::vector<int32_t>{2, 0, 1});
}

TEST_CASE("argmax_confidence refuses non-4D logits") {
  REQUIRE_THROWS_WITH(ops::argmax_confidence(Tensor::zeros({2, 3})), Catch::Matchers::Contains("rank 4"));
}
