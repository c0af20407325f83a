// Channel concat and slice and their gradients: exact copies, checked element by element.
#include <catch2/catch.hpp>

#include "heatnet/error.hpp"
#include "heatnet/ops/channels.hpp"
#include "support/op_check.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {

// Channels [c0, c0 + c) of an [n, C, inner] host tensor.
std::vector<float> host_slice(const std::vector<float>& x, int64_t n, int64_t C, int64_t inner, int64_t c0, int64_t c) {
  std::vector<float> out;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t k = c0; k < c0 + c; ++k)
      for (int64_t j = 0; j < inner; ++j) out.push_back(x[(i * C + k) * inner + j]);
  return out;
}

}  // namespace

TEST_CASE("channel_concat joins parts along dimension 1 and its backward splits them") {
  for (Shape base : {Shape{2, 0, 4, 5}, Shape{3, 0, 1, 7}, Shape{2, 0}}) {
    const std::vector<int64_t> channels{3, 1, 4};
    const int64_t n = base[0], inner = base.size() > 2 ? base[2] * base[3] : 1;
    std::vector<Tensor> parts;
    std::vector<std::vector<float>> values;
    for (size_t i = 0; i < channels.size(); ++i) {
      Shape s = base;
      s[1] = channels[i];
      values.push_back(random_floats(size_t(shape_numel(s)), uint32_t(i + 1)));
      parts.push_back(Tensor::from(s, values.back()));
    }
    Tensor cat = ops::channel_concat(parts);
    INFO("base " << shape_string(base));
    REQUIRE(cat.dim(1) == 8);
    auto got = cat.to_vector<float>();
    int64_t c0 = 0;
    for (size_t i = 0; i < channels.size(); ++i) {
      CHECK(first_mismatch(host_slice(got, n, 8, inner, c0, channels[i]), values[i]) == -1);
      c0 += channels[i];
    }
    auto back = ops::channel_concat_backward(cat, channels);
    REQUIRE(back.size() == 3);
    for (size_t i = 0; i < channels.size(); ++i) {
      CHECK(back[i].shape() == parts[i].shape());
      CHECK(first_mismatch(back[i].to_vector<float>(), values[i]) == -1);
    }
  }
}

TEST_CASE("channel_slice copies a channel range and its backward pads with zeros") {
  Shape shape{3, 7, 5, 3};
  auto x = random_floats(size_t(shape_numel(shape)), 11);
  Tensor tx = Tensor::from(shape, x);
  for (auto [b, e] : {std::pair<int64_t, int64_t>{0, 7}, {2, 5}, {6, 7}, {3, 3}}) {
    Tensor s = ops::channel_slice(tx, b, e);
    INFO("channels [" << b << ", " << e << ")");
    CHECK(s.shape() == Shape{3, e - b, 5, 3});
    CHECK(first_mismatch(s.to_vector<float>(), host_slice(x, 3, 7, 15, b, e - b)) == -1);
    Tensor g = ops::channel_slice_backward(s, 7, b);
    auto want = x;
    for (int64_t i = 0; i < shape_numel(shape); ++i) {
      int64_t k = (i / 15) % 7;
      if (k < b || k >= e) want[i] = 0.0f;
    }
    CHECK(first_mismatch(g.to_vector<float>(), want) == -1);
  }
}

TEST_CASE("channel ops accept views at unaligned offsets") {
  auto x = random_floats(5 * 3 * 7, 21);
  Tensor tx = Tensor::from({5, 3, 7}, x);
  Tensor v = tx.slice_rows(1, 4);  // 84 bytes in
  Tensor cat = ops::channel_concat({v, ops::channel_slice(v, 1, 2)});
  auto got = cat.to_vector<float>();
  for (int64_t i = 0; i < 3; ++i)
    for (int64_t k = 0; k < 4; ++k)
      for (int64_t j = 0; j < 7; ++j) {
        float want = x[((i + 1) * 3 + (k < 3 ? k : 1)) * 7 + j];
        REQUIRE(got[(i * 4 + k) * 7 + j] == want);
      }
}

TEST_CASE("channel ops validate their arguments") {
  CHECK_THROWS_WITH(ops::channel_concat({Tensor::zeros({2, 3, 4}), Tensor::zeros({2, 3, 5})}),
                    Catch::Contains("outside dimension 1"));
  CHECK_THROWS_AS(ops::channel_concat({}), Error);
  CHECK_THROWS_AS(ops::channel_slice(Tensor::zeros({2, 3, 4}), 2, 4), Error);
  CHECK_THROWS_AS(ops::channel_concat_backward(Tensor::zeros({2, 3, 4}), {1, 1}), Error);
  CHECK_THROWS_AS(ops::channel_slice_backward(Tensor::zeros({2, 3, 4}), 4, 2), Error);
}
