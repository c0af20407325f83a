// conv2d on the cpu-device path, ninth round (3x3 layers): the weight pack made 4 x 4 channels a
// lane from vec4 loads (pack_taps_quad) holds pack_taps_grid's values, so forward and grad-input
// keep their bits (HEATNET_CONV_QPACK_LEGACY=1 brings back pack_taps_grid); grad-weight over one
// padded copy of x with whole (c, r) rows of taps a lane (cpu_wgrad_rowtaps at stride 1) keeps the
// shifted-pack kernel's bits (HEATNET_CONV_ROWTAPS3_LEGACY=1 brings that back).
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

TEST_CASE("conv2d cpu-device 3x3 quad weight pack gives pack_taps_grid's bits") {
  // Channel counts % 4 == 0 (the pack's condition) with ragged 32- and 16-channel blocks, padding
  // 1, dilation 2, stride 2 (forward only takes the pack there), and a batch of 2.
  const std::vector<ConvShape> shapes = {
      {2, 8, 12, 12, 20, 3, 3, 1, 1, 1, 1, 1, 1},  {1, 12, 16, 16, 36, 3, 3, 1, 1, 1, 1, 1, 1},
      {1, 16, 12, 12, 8, 3, 3, 1, 1, 2, 2, 2, 2},  {1, 32, 10, 10, 64, 3, 3, 2, 2, 1, 1, 1, 1},
      {1, 4, 8, 8, 4, 3, 3, 1, 1, 0, 0, 1, 1},
  };
  uint32_t seed = 1500;
  for (const ConvShape& s : shapes) {
    INFO(std::to_string(s.C) + "->" + std::to_string(s.K) + " @" + std::to_string(s.H) + " stride " +
         std::to_string(s.sh) + " dilation " + std::to_string(s.dh));
    const ops::Conv2dParams p{s.sh, s.sw, s.ph, s.pw, s.dh, s.dw};
    Tensor x = Tensor::from({s.N, s.C, s.H, s.W}, test::random_floats(s.x_size(), seed += 10));
    Tensor w = Tensor::from({s.K, s.C, s.R, s.S}, test::random_floats(s.w_size(), seed + 1));
    Tensor b = Tensor::from({s.K}, test::random_floats(size_t(s.K), seed + 2));
    Tensor dy = Tensor::from({s.N, s.K, s.P(), s.Q()}, test::random_floats(s.y_size(), seed + 3));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_QPACK_LEGACY",
                                    [&] { return ops::conv2d(x, w, &b, p, ConvPath::CpuDevice).to_vector<float>(); }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_QPACK_LEGACY", [&] {
      return ops::conv2d_backward(dy, x, w, true, false, false, p, ConvPath::CpuDevice).grad_input.to_vector<float>();
    }));
    // ... and both match the double reference (the bits alone would not catch a shared mistake).
    const std::vector<double> wd = test::to_double(w.to_vector<float>()), bd = test::to_double(b.to_vector<float>());
    const std::vector<float> y = ops::conv2d(x, w, &b, p, ConvPath::CpuDevice).to_vector<float>();
    CHECK(test::rel_l2(y, test::ref_conv_forward(s, test::to_double(x.to_vector<float>()), wd, &bd)) <= 1e-5);
    const std::vector<float> dx =
        ops::conv2d_backward(dy, x, w, true, false, false, p, ConvPath::CpuDevice).grad_input.to_vector<float>();
    CHECK(test::rel_l2(dx, test::ref_conv_grad_input(s, test::to_double(dy.to_vector<float>()), wd)) <= 1e-5);
  }
}

// The same products in the same order as cpu_wgrad_lwd / wd over the S-copy pack, with that
// kernel's split count: its bits, with one split and several, padding 1 and dilation 2 padding 2,
// ragged channel blocks and (c, r) row groups, C = 3 and 7, row stride 2, batch chunks (the per-tap
// pack fits a binding, so both paths run).
TEST_CASE("conv2d cpu-device 3x3 row-taps grad-weight gives the shifted-pack kernel's bits") {
  const std::vector<ConvShape> shapes = {
      {2, 12, 16, 16, 20, 3, 3, 1, 1, 1, 1, 1, 1}, {1, 7, 12, 8, 33, 3, 3, 1, 1, 1, 1, 1, 1},
      {1, 16, 20, 24, 16, 3, 3, 1, 1, 2, 2, 2, 2}, {2, 3, 9, 16, 8, 3, 3, 2, 1, 1, 1, 1, 1},  // row stride 2
      {1, 8, 8, 8, 64, 3, 3, 1, 1, 1, 1, 1, 1},
  };
  uint32_t seed = 1700;
  for (const char* groups : {"1", "4", "64"}) {
    setenv("HEATNET_WGRAD_GROUPS", groups, 1);
    for (const ConvShape& s : shapes) {
      INFO(std::to_string(s.N) + "x" + std::to_string(s.C) + "x" + std::to_string(s.H) + "x" + std::to_string(s.W) +
           " K=" + std::to_string(s.K) + " HEATNET_WGRAD_GROUPS=" + groups);
      const ops::Conv2dParams p{s.sh, s.sw, s.ph, s.pw, s.dh, s.dw};
      Tensor x = Tensor::from({s.N, s.C, s.H, s.W}, test::random_floats(s.x_size(), seed += 10));
      Tensor w = Tensor::from({s.K, s.C, s.R, s.S}, test::random_floats(s.w_size(), seed + 1));
      Tensor dy = Tensor::from({s.N, s.K, s.P(), s.Q()}, test::random_floats(s.y_size(), seed + 2));
      auto grad_weight = [&] {
        return ops::conv2d_backward(dy, x, w, false, true, false, p, ConvPath::CpuDevice).grad_weight.to_vector<float>();
      };
      CHECK(test::same_bits_as_legacy("HEATNET_CONV_ROWTAPS3_LEGACY", grad_weight));
      CHECK(test::rel_l2(grad_weight(), test::ref_conv_grad_weight(s, test::to_double(dy.to_vector<float>()),
                                                                   test::to_double(x.to_vector<float>()))) <= 1e-5);
    }
  }
  unsetenv("HEATNET_WGRAD_GROUPS");
  test::SmallChunks small(16384);  // two images a chunk
  const ConvShape s{5, 8, 16, 16, 16, 3, 3, 1, 1, 1, 1, 1, 1};
  Tensor x = Tensor::from({s.N, s.C, s.H, s.W}, test::random_floats(s.x_size(), 1800));
  Tensor dy = Tensor::from({s.N, s.K, s.P(), s.Q()}, test::random_floats(s.y_size(), 1801));
  Tensor w = Tensor::from({s.K, s.C, s.R, s.S}, test::random_floats(s.w_size(), 1802));
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_ROWTAPS3_LEGACY", [&] {
    return ops::conv2d_backward(dy, x, w, false, true, false, {1, 1, 1, 1, 1, 1}, ConvPath::CpuDevice)
        .grad_weight.to_vector<float>();
  }));
}
