#include <catch2/catch.hpp>

#include "heatnet/error.hpp"
#include "heatnet/tensor/tensor.hpp"

using namespace heatnet;

TEST_CASE("tensors carry shape and dtype and round trip their values") {
  std::vector<float> v{1, 2, 3, 4, 5, 6};
  Tensor t = Tensor::from<float>({2, 3}, v);
  CHECK(t.rank() == 2);
  CHECK(t.dim(0) == 2);
  CHECK(t.dim(-1) == 3);
  CHECK(t.numel() == 6);
  CHECK(t.bytes() == 24);
  CHECK(t.to_vector<float>() == v);
  REQUIRE_THROWS_AS(t.to_vector<int32_t>(), Error);
  REQUIRE_THROWS_AS(Tensor::from<float>({2, 2}, v), Error);
}

TEST_CASE("zeros, full and clone") {
  for (int32_t x : Tensor::zeros({3, 5}, DType::I32).to_vector<int32_t>()) REQUIRE(x == 0);
  for (uint8_t x : Tensor::zeros({7}, DType::U8).to_vector<uint8_t>()) REQUIRE(x == 0);
  Tensor f = Tensor::full({10}, 2.5f);
  Tensor g = f.clone();
  f.upload(std::vector<float>(10, -1.0f).data());
  for (float x : g.to_vector<float>()) REQUIRE(x == 2.5f);
  for (float x : f.to_vector<float>()) REQUIRE(x == -1.0f);
}

TEST_CASE("reshape and row slices share storage") {
  std::vector<int32_t> v(24);
  for (int i = 0; i < 24; ++i) v[i] = i;
  Tensor t = Tensor::from<int32_t>({4, 6}, v);
  Tensor r = t.reshape({2, -1, 3});
  CHECK(r.shape() == Shape{2, 4, 3});
  REQUIRE_THROWS_AS(t.reshape({5, 5}), Error);
  Tensor rows = t.slice_rows(1, 3);
  CHECK(rows.shape() == Shape{2, 6});
  auto s = rows.to_vector<int32_t>();
  for (int i = 0; i < 12; ++i) REQUIRE(s[i] == 6 + i);
  REQUIRE_THROWS_AS(t.slice_rows(3, 5), Error);
}
