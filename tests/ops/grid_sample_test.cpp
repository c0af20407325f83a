// grid_sample (bilinear, zeros padding, both align_corners) and its deterministic gradients.
#include <catch2/catch.hpp>

#include <algorithm>

#include "heatnet/ops/grid_sample.hpp"
#include "support/op_check.hpp"
#include "support/reference_losses.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
struct Case {
  ref::GridShape s;
  float reach;  // grid values in [-reach, reach]: beyond 1 samples the zero padding
};
}  // namespace

TEST_CASE("grid_sample forward and both gradients match the reference") {
  uint32_t seed = 600;
  for (Case c : {Case{{2, 3, 5, 7, 4, 6, false}, 1.2f}, Case{{1, 1, 9, 4, 11, 13, true}, 1.1f},
                 Case{{3, 2, 1, 5, 3, 2, false}, 1.0f}, Case{{1, 4, 6, 6, 12, 12, true}, 0.5f},
                 Case{{2, 6, 5, 8, 7, 9, false}, 1.1f}})  // 6 channels: a full and a partial channel quad
    for (bool align : {false, true}) {
      ref::GridShape s = c.s;
      s.align = align;
      INFO("N C H W Ho Wo " << s.N << " " << s.C << " " << s.H << " " << s.W << " " << s.Ho << " " << s.Wo << " align " << align);
      Shape in_shape{int64_t(s.N), int64_t(s.C), int64_t(s.H), int64_t(s.W)};
      auto iv = random_floats(s.N * s.C * s.H * s.W, seed++);
      auto gv = random_floats(s.N * s.Ho * s.Wo * 2, seed++, -c.reach, c.reach);
      auto ov = random_floats(s.N * s.C * s.Ho * s.Wo, seed++);
      Tensor in = Tensor::from<float>(in_shape, iv);
      Tensor grid = Tensor::from<float>({int64_t(s.N), int64_t(s.Ho), int64_t(s.Wo), 2}, gv);
      Tensor go = Tensor::from<float>({int64_t(s.N), int64_t(s.C), int64_t(s.Ho), int64_t(s.Wo)}, ov);
      CHECK(rel_l2(ops::grid_sample(in, grid, align).to_vector<float>(), ref::grid_sample(to_double(iv), to_double(gv), s)) <= 1e-5);
      ref::Vec gin, ggrid;
      ref::grid_sample_backward(to_double(ov), to_double(iv), to_double(gv), s, gin, ggrid);
      auto got_in = ops::grid_sample_backward_input(go, grid, in_shape, align).to_vector<float>();
      CHECK(rel_l2(got_in, gin) <= 1e-5);
      CHECK(rel_l2(ops::grid_sample_backward_grid(go, in, grid, align).to_vector<float>(), ggrid) <= 1e-5);
      // Deterministic: the same bits again.
      CHECK(first_mismatch(ops::grid_sample_backward_input(go, grid, in_shape, align).to_vector<float>(), got_in) == -1);
    }
}

TEST_CASE("many output pixels sampling one input pixel give the same bits every run") {
  Shape in_shape{1, 2, 3, 3};
  std::vector<float> gv(2 * 40 * 40, 0.05f);  // every sample near the centre
  auto ov = random_floats(2 * 40 * 40, 7);
  Tensor grid = Tensor::from<float>({1, 40, 40, 2}, gv), go = Tensor::from<float>({1, 2, 40, 40}, ov);
  auto first = ops::grid_sample_backward_input(go, grid, in_shape).to_vector<float>();
  for (int i = 0; i < 3; ++i) CHECK(first_mismatch(ops::grid_sample_backward_input(go, grid, in_shape).to_vector<float>(), first) == -1);
  ref::Vec gin, ggrid;
  ref::grid_sample_backward(to_double(ov), ref::Vec(18, 1.0), to_double(gv), {1, 2, 3, 3, 40, 40, false}, gin, ggrid);
  CHECK(rel_l2(first, gin) <= 1e-5);
}

TEST_CASE("grid_sample reference gradients agree with finite differences") {
  ref::GridShape s{1, 2, 4, 5, 3, 3, false};
  auto in = to_double(random_floats(40, 21)), grid = to_double(random_floats(18, 22, -1.1f, 1.1f));
  auto g = to_double(random_floats(18, 23));
  for (bool align : {false, true}) {
    s.align = align;
    ref::Vec gin, ggrid;
    ref::grid_sample_backward(g, in, grid, s, gin, ggrid);
    CHECK(rel_l2(gin, finite_difference_grad([&](const ref::Vec& v) { return ref::grid_sample(v, grid, s); }, in, g)) <= 1e-6);
    CHECK(rel_l2(ggrid, finite_difference_grad([&](const ref::Vec& v) { return ref::grid_sample(in, v, s); }, grid, g)) <= 1e-6);
  }
}

TEST_CASE("an empty grid samples nothing: zero input gradient") {
  Tensor grid = Tensor::zeros({2, 0, 3, 2}), go = Tensor::zeros({2, 3, 0, 3});
  CHECK(ops::grid_sample(Tensor::zeros({2, 3, 4, 4}), grid).numel() == 0);
  auto gin = ops::grid_sample_backward_input(go, grid, {2, 3, 4, 4}).to_vector<float>();
  CHECK(std::all_of(gin.begin(), gin.end(), [](float v) { return v == 0.0f; }));
}

TEST_CASE("grid_sample refuses a grid of the wrong shape") {
  REQUIRE_THROWS_WITH(ops::grid_sample(Tensor::zeros({1, 1, 4, 4}), Tensor::zeros({1, 4, 4, 3})), Catch::Matchers::Contains("(N, Hout, Wout, 2)"));
  REQUIRE_THROWS_WITH(ops::grid_sample(Tensor::zeros({2, 1, 4, 4}), Tensor::zeros({1, 4, 4, 2})), Catch::Matchers::Contains("input's N"));
}

namespace {
// Lowers the input gradient's loop limits for one scope (restores the defaults after).
struct SmallGridLimits {
  SmallGridLimits(uint32_t chunk, uint64_t trips, uint64_t blocks) {
    ops::detail::set_grid_sample_loop_limits_for_testing(chunk, trips, blocks);
  }
  ~SmallGridLimits() { ops::detail::set_grid_sample_loop_limits_for_testing(0, 0, 0); }
};
}  // namespace

// llvmpipe ends an invocation's loops after 65,535 iterations: the per-pixel sort (once one
// insertion sort, ~L^2 / 2 trips for a list of L) and the gather (L trips) must split.
TEST_CASE("grid_sample input gradient sorts and sums lists longer than the loop limits") {
  const int64_t N = 3, C = 5, H = 16, W = 16, Ho = 40, Wo = 40;  // 5 channels: two channel quads
  auto gv = random_floats(N * Ho * Wo * 2, 31, -1.05f, 1.05f);
  for (size_t i = 0; i < gv.size() / 2; i += 3) gv[2 * i] = gv[2 * i + 1] = 0.03f;  // a third on one pixel
  auto ov = random_floats(N * C * Ho * Wo, 32);
  Tensor grid = Tensor::from<float>({N, Ho, Wo, 2}, gv), go = Tensor::from<float>({N, C, Ho, Wo}, ov);
  Shape in_shape{N, C, H, W};
  auto full = ops::grid_sample_backward_input(go, grid, in_shape).to_vector<float>();
  ref::Vec gin, ggrid;
  ref::grid_sample_backward(to_double(ov), ref::Vec(N * C * H * W, 1.0), to_double(gv),
                            {size_t(N), size_t(C), size_t(H), size_t(W), size_t(Ho), size_t(Wo), false}, gin, ggrid);
  CHECK(rel_l2(full, gin) <= 1e-5);
  {
    SmallGridLimits small(4, 16, 1);  // chunks of 4 keys, passes of 16 entries, one sample a piece
    auto split = ops::grid_sample_backward_input(go, grid, in_shape).to_vector<float>();
    CHECK(first_mismatch(split, full) == -1);  // the same sum order, so the same bits
    for (int i = 0; i < 2; ++i)
      CHECK(first_mismatch(ops::grid_sample_backward_input(go, grid, in_shape).to_vector<float>(), full) == -1);
  }
}

TEST_CASE("grid_sample input gradient of 36000 output pixels on one input pixel") {
  const int64_t Ho = 180, Wo = 200;  // every list holds 36,000 keys: more than 32,768 trips
  std::vector<float> gv(Ho * Wo * 2, 0.05f);
  auto ov = random_floats(Ho * Wo, 41);
  Tensor grid = Tensor::from<float>({1, Ho, Wo, 2}, gv), go = Tensor::from<float>({1, 1, Ho, Wo}, ov);
  auto first = ops::grid_sample_backward_input(go, grid, {1, 1, 3, 3}).to_vector<float>();
  ref::Vec gin, ggrid;
  ref::grid_sample_backward(to_double(ov), ref::Vec(9, 1.0), to_double(gv), {1, 1, 3, 3, size_t(Ho), size_t(Wo), false}, gin, ggrid);
  CHECK(rel_l2(first, gin) <= 1e-5);
  CHECK(first_mismatch(ops::grid_sample_backward_input(go, grid, {1, 1, 3, 3}).to_vector<float>(), first) == -1);
}

TEST_CASE("grid_sample input gradient refuses an input image beyond the scan's loop limit") {
  SmallGridLimits small(0, 0, 1);  // 256 pixels a sample at most
  Tensor grid = Tensor::zeros({1, 2, 2, 2}), go = Tensor::zeros({1, 1, 2, 2});
  REQUIRE_THROWS_WITH(ops::grid_sample_backward_input(go, grid, {1, 1, 17, 16}),
                      Catch::Matchers::Contains("grid_sample_backward_input") && Catch::Matchers::Contains("loop limit"));
  CHECK(ops::grid_sample_backward_input(go, grid, {1, 1, 16, 16}).numel() == 256);
}

TEST_CASE("grid_sample refuses more channels than llvmpipe's loop limit allows") {
  REQUIRE_THROWS_WITH(ops::grid_sample(Tensor::zeros({1, 7000, 1, 1}), Tensor::zeros({1, 1, 1, 2})),
                      Catch::Matchers::Contains("grid_sample") && Catch::Matchers::Contains("loop limit"));
  CHECK(ops::grid_sample(Tensor::zeros({1, 2048, 1, 1}), Tensor::zeros({1, 1, 1, 2})).numel() == 2048);
}
