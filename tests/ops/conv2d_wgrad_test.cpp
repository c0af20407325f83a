// conv2d on the cpu-device path, seventh round (issue 3, mostly grad-weight): each new kernel
// against the one its switch brings back, bit for bit where the adds are the same, else against
// the double-precision CPU reference.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "heatnet/ops/conv2d.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/reference_conv.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using heatnet::ops::ConvPath;
using heatnet::test::ConvShape;

namespace {

// Several grad-weight splits (rows / 8 > 1), 1x1 and 3x3, odd and even column vec4 counts,
// channel counts that leave ragged tiles, the RGB stem's C = 3 at stride 2.
const std::vector<ConvShape> kShapes = {
    {2, 8, 16, 20, 12, 3, 3, 1, 1, 1, 1, 1, 1},
    {2, 12, 16, 16, 20, 3, 3, 1, 1, 1, 1, 1, 1},
    {1, 16, 32, 32, 16, 1, 1, 1, 1, 0, 0, 1, 1},
    {1, 40, 8, 8, 36, 1, 1, 1, 1, 0, 0, 1, 1},
    {2, 3, 30, 32, 10, 7, 7, 2, 2, 3, 3, 1, 1},
    {1, 7, 12, 12, 33, 3, 3, 1, 1, 2, 2, 2, 2},
    {1, 64, 8, 8, 80, 1, 1, 1, 1, 0, 0, 1, 1},   // 1x1 with a ragged last 32-channel block
    {1, 3, 32, 32, 40, 7, 7, 2, 2, 3, 3, 1, 1},  // the stem's taps, ragged 16-channel blocks
};

ops::Conv2dParams params_of(const ConvShape& s) { return {s.sh, s.sw, s.ph, s.pw, s.dh, s.dw}; }

struct Problem {
  ConvShape s;
  Tensor x, w, dy;
  explicit Problem(const ConvShape& shape, uint32_t seed)
      : s(shape),
        x(Tensor::from({s.N, s.C, s.H, s.W}, test::random_floats(s.x_size(), seed))),
        w(Tensor::from({s.K, s.C, s.R, s.S}, test::random_floats(s.w_size(), seed + 1))),
        dy(Tensor::from({s.N, s.K, s.P(), s.Q()}, test::random_floats(s.y_size(), seed + 2))) {}
  std::vector<float> grad_weight() const {
    return ops::conv2d_backward(dy, x, w, false, true, false, params_of(s), ConvPath::CpuDevice)
        .grad_weight.to_vector<float>();
  }
  // The double reference of grad_weight() on this problem's own x and dy.
  std::vector<double> reference_grad_weight() const {
    return test::ref_conv_grad_weight(s, test::to_double(dy.to_vector<float>()), test::to_double(x.to_vector<float>()));
  }
  std::vector<float> grad_bias() const {
    return ops::conv2d_backward(dy, x, w, false, false, true, params_of(s), ConvPath::CpuDevice)
        .grad_bias.to_vector<float>();
  }
};

std::string describe(const ConvShape& s) {
  return std::to_string(s.N) + "x" + std::to_string(s.C) + "x" + std::to_string(s.H) + "x" + std::to_string(s.W) +
         " K=" + std::to_string(s.K) + " " + std::to_string(s.R) + "x" + std::to_string(s.S);
}

}  // namespace

// The split partials summed a vec4 a lane: the same sums in the same order as the float kernel.
TEST_CASE("conv2d grad-weight split sums by vec4s give the float kernel's bits") {
  uint32_t seed = 900;
  for (const ConvShape& s : kShapes) {
    INFO(describe(s));
    Problem p(s, seed += 10);
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_RSPLIT_LEGACY", [&] { return p.grad_weight(); }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_RSPLIT_LEGACY", [&] { return p.grad_bias(); }));
  }
  // Bindings of 8192 floats: one image a chunk, groups of chunks added to the last (ACCUMULATE).
  test::SmallChunks small(8192);
  Problem p({6, 8, 12, 12, 32, 3, 3, 1, 1, 1, 1, 1, 1}, 77);
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_RSPLIT_LEGACY", [&] { return p.grad_weight(); }));
}

// Grad-weight sums and the shifted pack stored as 64-bit halves (shaderInt64): the same values.
TEST_CASE("conv2d cpu-device 64-bit stores give the vec4 stores' bits") {
  uint32_t seed = 950;
  for (const ConvShape& s : kShapes) {
    INFO(describe(s));
    Problem p(s, seed += 10);
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_STORE64_LEGACY", [&] { return p.grad_weight(); }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_WIDE8_LEGACY", [&] { return p.grad_weight(); }));  // 8 a store
    // The forward and grad-input read the pack too.
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_STORE64_LEGACY", [&] {
      return ops::conv2d(p.x, p.w, nullptr, params_of(s), ConvPath::CpuDevice).to_vector<float>();
    }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_STORE64_LEGACY", [&] {
      return ops::conv2d_backward(p.dy, p.x, p.w, true, false, false, params_of(s), ConvPath::CpuDevice)
          .grad_input.to_vector<float>();
    }));
  }
}

// The seventh round's grad-weight tiles (k32_c16 on 1x1, k16_c16 elsewhere) and the fifth's.
TEST_CASE("conv2d cpu-device grad-weight tiles match the CPU reference") {
  uint32_t seed = 990;
  for (const char* legacy : {"0", "1"}) {
    setenv("HEATNET_CONV_WTILE_LEGACY", legacy, 1);
    for (const ConvShape& s : kShapes) {
      INFO(describe(s) << " HEATNET_CONV_WTILE_LEGACY=" << legacy);
      Problem p(s, seed += 10);
      std::vector<double> ref = p.reference_grad_weight();
      CHECK(test::rel_l2(p.grad_weight(), ref) <= 1e-5);
    }
  }
  unsetenv("HEATNET_CONV_WTILE_LEGACY");
}

// Partials written [column][k] where C*R*S % 4 != 0 (the stem): the same sums in the same
// order, so the float stores' bits; with groups of batch chunks too (ACCUMULATE).
TEST_CASE("conv2d grad-weight transposed partials give the float stores' bits") {
  // The stem's shapes would take the row-taps kernel (no transposed partials) on both sides.
  setenv("HEATNET_CONV_ROWTAPS_LEGACY", "1", 1);
  uint32_t seed = 1100;
  for (const ConvShape& s : kShapes) {
    INFO(describe(s));
    Problem p(s, seed += 10);
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_PART_T_LEGACY", [&] { return p.grad_weight(); }));
  }
  test::SmallChunks small(8192);
  Problem p({6, 3, 24, 24, 16, 7, 7, 2, 2, 3, 3, 1, 1}, 78);
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_PART_T_LEGACY", [&] { return p.grad_weight(); }));
  unsetenv("HEATNET_CONV_ROWTAPS_LEGACY");
}

// The shifted pack with all S taps of a row a lane (3x3 padding 1, 3x3 dilation 2 padding 2,
// the 7x7/2 stem): the same values as pack_shift_vec, so every pass keeps its bits.
TEST_CASE("conv2d cpu-device all-taps pack gives the per-tap pack's bits") {
  setenv("HEATNET_CONV_ROWTAPS_LEGACY", "1", 1);  // the stem's grad-weight reads the S-copy pack
  uint32_t seed = 1200;
  for (const ConvShape& s : kShapes) {
    INFO(describe(s));
    Problem p(s, seed += 10);
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_TAPPACK_LEGACY", [&] { return p.grad_weight(); }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_TAPPACK_LEGACY", [&] {
      return ops::conv2d(p.x, p.w, nullptr, params_of(s), ConvPath::CpuDevice).to_vector<float>();
    }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_TAPPACK_LEGACY", [&] {
      return ops::conv2d_backward(p.dy, p.x, p.w, true, false, false, params_of(s), ConvPath::CpuDevice)
          .grad_input.to_vector<float>();
    }));
  }
  unsetenv("HEATNET_CONV_ROWTAPS_LEGACY");
}

// 1x1 layers with few output cells read their weights in place (RAW_W); 16 output channels a
// lane instead of 32 make the same sums in the same order, so the same bits.
TEST_CASE("conv2d cpu-device in-place 1x1 weights with 16 channels a lane give the 32-channel bits") {
  for (const ConvShape& s :
       {ConvShape{1, 64, 8, 8, 80, 1, 1, 1, 1, 0, 0, 1, 1}, ConvShape{1, 40, 8, 8, 36, 1, 1, 1, 1, 0, 0, 1, 1}}) {
    INFO(describe(s));
    Problem p(s, 1300);
    Tensor b = Tensor::from({s.K}, test::random_floats(size_t(s.K), 1303));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_RAWTILE_LEGACY", [&] {
      return ops::conv2d(p.x, p.w, &b, params_of(s), ConvPath::CpuDevice).to_vector<float>();
    }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_RAWTILE_LEGACY", [&] {
      return ops::conv2d_backward(p.dy, p.x, p.w, true, false, false, params_of(s), ConvPath::CpuDevice)
          .grad_input.to_vector<float>();
    }));
  }
}

// Grad-weight's row splits (HEATNET_WGRAD_GROUPS; 32 workgroups by default): one split and many
// all match the double reference, and each is the same bits run after run.
TEST_CASE("conv2d cpu-device grad-weight split counts match the CPU reference") {
  uint32_t seed = 1400;
  for (const char* groups : {"1", "4", "64"}) {
    setenv("HEATNET_WGRAD_GROUPS", groups, 1);
    for (const ConvShape& s : kShapes) {
      INFO(describe(s) << " HEATNET_WGRAD_GROUPS=" << groups);
      Problem p(s, seed += 10);
      std::vector<double> ref = p.reference_grad_weight();
      const std::vector<float> got = p.grad_weight();
      CHECK(test::rel_l2(got, ref) <= 1e-5);
      CHECK(got == p.grad_weight());
    }
  }
  unsetenv("HEATNET_WGRAD_GROUPS");
  // Test chunks of 8192 floats: batch chunks in groups, each added to the last, with one split.
  setenv("HEATNET_WGRAD_GROUPS", "1", 1);
  test::SmallChunks small(8192);
  const ConvShape s{6, 8, 12, 12, 32, 3, 3, 1, 1, 1, 1, 1, 1};
  Problem p(s, 79);
  std::vector<double> ref = p.reference_grad_weight();
  CHECK(test::rel_l2(p.grad_weight(), ref) <= 1e-5);
  unsetenv("HEATNET_WGRAD_GROUPS");
}

// Grad-weight at column stride 2 (the stem's 7x7/2, pad 3) over one padded copy of x, a lane's
// columns whole (c, r) rows of taps: the same products in the same order as the kernel over the
// pack of S copies, so its bits, with one split and with several, odd widths and ragged
// channel blocks, in batch chunks too.
TEST_CASE("conv2d cpu-device stride-2 row-taps grad-weight gives the shifted-pack kernel's bits") {
  const std::vector<ConvShape> shapes = {
      {2, 3, 30, 32, 10, 7, 7, 2, 2, 3, 3, 1, 1}, {1, 3, 32, 32, 40, 7, 7, 2, 2, 3, 3, 1, 1},
      {3, 1, 16, 16, 8, 7, 7, 2, 2, 3, 3, 1, 1},  {1, 4, 17, 48, 64, 7, 7, 2, 2, 3, 3, 1, 1},
      {2, 3, 64, 64, 64, 7, 7, 2, 2, 3, 3, 1, 1}, {1, 3, 20, 31, 16, 7, 7, 2, 2, 3, 3, 1, 1},  // W % 4 != 0
  };
  uint32_t seed = 1500;
  for (const char* groups : {"1", "64"}) {
    setenv("HEATNET_WGRAD_GROUPS", groups, 1);
    for (const ConvShape& s : shapes) {
      INFO(describe(s) << " HEATNET_WGRAD_GROUPS=" << groups);
      Problem p(s, seed += 10);
      CHECK(test::same_bits_as_legacy("HEATNET_CONV_ROWTAPS_LEGACY", [&] { return p.grad_weight(); }));
      std::vector<double> ref = p.reference_grad_weight();
      CHECK(test::rel_l2(p.grad_weight(), ref) <= 1e-5);
    }
  }
  unsetenv("HEATNET_WGRAD_GROUPS");
  test::SmallChunks small(8192);
  Problem p({6, 3, 24, 32, 16, 7, 7, 2, 2, 3, 3, 1, 1}, 1600);
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_ROWTAPS_LEGACY", [&] { return p.grad_weight(); }));
}
