// conv2d on the cpu-device path, tenth round. cpu_direct with its channel blocks along workgroup x
// and its cell groups along y (flags & 4), so that llvmpipe's per-thread runs of workgroups split
// the work by image and rows like the pack before it, computes the same sums in the same order:
// the bits of the older order (HEATNET_CONV_BLOCKS_X_LEGACY=1) for every cpu_direct variant; the
// flat-tap kernel's m16_n4 tile, the bits of m32_n2 (HEATNET_CONV_TILE3_LEGACY=1): a tile only
// picks which outputs a lane sums, each in the same order; one image's shifted pack made by halves
// of its rows (pack_shift_taps _rh) holds the plane-major pass's values
// (HEATNET_CONV_PACK_HALVES_LEGACY=1), odd channel and row counts included.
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
void check_blocks_x(const ConvShape& s, uint32_t seed) {
  INFO(std::to_string(s.N) + "x" + std::to_string(s.C) + "x" + std::to_string(s.H) + "x" + std::to_string(s.W) +
       " K=" + std::to_string(s.K) + " " + std::to_string(s.R) + "x" + std::to_string(s.S) + " stride " +
       std::to_string(s.sh));
  const ops::Conv2dParams p{s.sh, s.sw, s.ph, s.pw, s.dh, s.dw};
  Tensor x = Tensor::from({s.N, s.C, s.H, s.W}, test::random_floats(s.x_size(), seed));
  Tensor w = Tensor::from({s.K, s.C, s.R, s.S}, test::random_floats(s.w_size(), seed + 1));
  Tensor b = Tensor::from({s.K}, test::random_floats(size_t(s.K), seed + 2));
  Tensor dy = Tensor::from({s.N, s.K, s.P(), s.Q()}, test::random_floats(s.y_size(), seed + 3));
  auto forward = [&] { return ops::conv2d(x, w, &b, p, ConvPath::CpuDevice).to_vector<float>(); };
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_BLOCKS_X_LEGACY", forward));
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_TILE3_LEGACY", forward));
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_PACK_HALVES_LEGACY", forward));
  const std::vector<double> wd = test::to_double(w.to_vector<float>()), bd = test::to_double(b.to_vector<float>());
  CHECK(test::rel_l2(forward(), test::ref_conv_forward(s, test::to_double(x.to_vector<float>()), wd, &bd)) <= 1e-5);
  if (s.sh != 1 || s.sw != 1) return;  // cpu_direct takes grad-input at stride 1 only
  auto grad_input = [&] {
    return ops::conv2d_backward(dy, x, w, true, false, false, p, ConvPath::CpuDevice).grad_input.to_vector<float>();
  };
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_BLOCKS_X_LEGACY", grad_input));
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_TILE3_LEGACY", grad_input));
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_PACK_HALVES_LEGACY", grad_input));
  CHECK(test::rel_l2(grad_input(), test::ref_conv_grad_input(s, test::to_double(dy.to_vector<float>()), wd)) <= 1e-5);
}
}  // namespace

TEST_CASE("conv2d cpu-device direct kernels with channel blocks along x give the older order's bits") {
  // The flat-tap 3x3 kernel (ragged 32- and 16-channel blocks, dilation 2), the stem's flat-K
  // kernel (C = 3, stride 2), 1x1 over the pack and reading raw weights (few cells), several
  // cell groups (more than 64 cells), an odd width, and the short 1x1 grad-input kernel.
  const std::vector<ConvShape> shapes = {
      {2, 8, 32, 32, 40, 3, 3, 1, 1, 1, 1, 1, 1},  {1, 12, 20, 20, 20, 3, 3, 1, 1, 2, 2, 2, 2},
      {2, 3, 24, 24, 24, 7, 7, 2, 2, 3, 3, 1, 1},  {2, 16, 16, 16, 36, 1, 1, 1, 1, 0, 0, 1, 1},
      {1, 32, 4, 4, 40, 1, 1, 1, 1, 0, 0, 1, 1},   {1, 5, 9, 12, 7, 3, 3, 1, 1, 1, 1, 1, 1},
      {1, 16, 48, 48, 128, 1, 1, 1, 1, 0, 0, 1, 1},  // grad-input over a 128-channel reduction: cpu_direct_short
      {1, 3, 24, 24, 24, 7, 7, 2, 2, 3, 3, 1, 1},  // the stem, one image: its pack by halves of the rows
  };
  uint32_t seed = 2000;
  for (const ConvShape& s : shapes) check_blocks_x(s, seed += 10);
}

TEST_CASE("conv2d cpu-device direct kernels with channel blocks along x keep their bits in batch chunks") {
  test::SmallChunks small(16384);  // at most two images a chunk
  check_blocks_x({5, 8, 16, 16, 16, 3, 3, 1, 1, 1, 1, 1, 1}, 2100);
}

// Row-taps grad-weight with 8 output channels a lane instead of 16 makes the same sums in the same
// order: the bits of HEATNET_CONV_ROWTAPS_K16_LEGACY=1, for the stem and both 3x3 kinds, ragged
// channel blocks, one split and several.
TEST_CASE("conv2d cpu-device row-taps grad-weight with 8 channels a lane gives the 16-channel bits") {
  const std::vector<ConvShape> shapes = {
      {2, 3, 24, 24, 20, 7, 7, 2, 2, 3, 3, 1, 1}, {1, 1, 32, 32, 64, 7, 7, 2, 2, 3, 3, 1, 1},
      {2, 12, 16, 16, 20, 3, 3, 1, 1, 1, 1, 1, 1}, {1, 16, 20, 24, 12, 3, 3, 1, 1, 2, 2, 2, 2},
  };
  uint32_t seed = 2300;
  for (const char* groups : {"1", "64"}) {
    setenv("HEATNET_WGRAD_GROUPS", groups, 1);
    for (const ConvShape& s : shapes) {
      INFO(std::to_string(s.N) + "x" + std::to_string(s.C) + "x" + std::to_string(s.H) + " K=" + std::to_string(s.K) +
           " " + std::to_string(s.R) + "x" + std::to_string(s.S) + " HEATNET_WGRAD_GROUPS=" + groups);
      const ops::Conv2dParams p{s.sh, s.sw, s.ph, s.pw, s.dh, s.dw};
      Tensor x = Tensor::from({s.N, s.C, s.H, s.W}, test::random_floats(s.x_size(), seed += 10));
      Tensor dy = Tensor::from({s.N, s.K, s.P(), s.Q()}, test::random_floats(s.y_size(), seed + 1));
      Tensor w = Tensor::from({s.K, s.C, s.R, s.S}, test::random_floats(s.w_size(), seed + 2));
      auto grad_weight = [&] {
        return ops::conv2d_backward(dy, x, w, false, true, false, p, ConvPath::CpuDevice).grad_weight.to_vector<float>();
      };
      CHECK(test::same_bits_as_legacy("HEATNET_CONV_ROWTAPS_K16_LEGACY", grad_weight));
      CHECK(test::rel_l2(grad_weight(), test::ref_conv_grad_weight(s, test::to_double(dy.to_vector<float>()),
                                                                   test::to_double(x.to_vector<float>()))) <= 1e-5);
    }
  }
  unsetenv("HEATNET_WGRAD_GROUPS");
}
