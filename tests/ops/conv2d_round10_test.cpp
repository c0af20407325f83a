// conv2d on the cpu-device path, tenth round (1x1 layers), loops turned round: grad-weight over
// split slices of exactly 8 column-vec4 pairs (cpu_wgrad_short) adds the same products in the
// same order as cpu_wgrad_wdv64w, grad-input reducing over exactly 128 channels
// (cpu_direct_short) the same as cpu_direct_va_1x1, so each keeps the bits of the kernel its
// switch brings back (HEATNET_CONV_WSHORT_LEGACY, HEATNET_CONV_DSHORT_LEGACY), and both match the
// double reference.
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

// 1x1 layers: 8x8 (one slice of 8 rows of 2 vec4s at batch 1, two at batch 2), 4x16 (8 steps
// over 4 rows of 4 vec4s), stride 2 (a pack), ragged 32- and 16-channel blocks and column groups
// past C (C = 24, 40), slices of other lengths (12x12, 32x32, 16x16: the step-loop kernel).
const std::vector<ConvShape> kShapes = {
    {1, 64, 8, 8, 80, 1, 1},  {2, 24, 8, 8, 40, 1, 1},   {1, 40, 4, 16, 36, 1, 1}, {1, 16, 16, 16, 24, 1, 1, 2, 2},
    {1, 16, 12, 12, 8, 1, 1}, {2, 32, 32, 32, 16, 1, 1}, {1, 8, 8, 8, 8, 1, 1},  {1, 32, 8, 32, 40, 1, 1},  // 32 steps: the step-loop kernel
    {1, 16, 16, 4, 16, 1, 1},  // Q4v = 1: not the new kernel
};

std::string describe(const ConvShape& s) {
  return std::to_string(s.N) + "x" + std::to_string(s.C) + "x" + std::to_string(s.H) + "x" + std::to_string(s.W) +
         " K=" + std::to_string(s.K) + " stride " + std::to_string(s.sh);
}

struct Problem {
  ConvShape s;
  ops::Conv2dParams p;
  Tensor x, w, dy;
  Problem(const ConvShape& shape, uint32_t seed)
      : s(shape),
        p{s.sh, s.sw, s.ph, s.pw, s.dh, s.dw},
        x(Tensor::from({s.N, s.C, s.H, s.W}, test::random_floats(s.x_size(), seed))),
        w(Tensor::from({s.K, s.C, s.R, s.S}, test::random_floats(s.w_size(), seed + 1))),
        dy(Tensor::from({s.N, s.K, s.P(), s.Q()}, test::random_floats(s.y_size(), seed + 3))) {}
  std::vector<float> grad_input() const {
    return ops::conv2d_backward(dy, x, w, true, false, false, p, ConvPath::CpuDevice).grad_input.to_vector<float>();
  }
  std::vector<float> grad_weight() const {
    return ops::conv2d_backward(dy, x, w, false, true, false, p, ConvPath::CpuDevice).grad_weight.to_vector<float>();
  }
};

}  // namespace

TEST_CASE("conv2d cpu-device short 1x1 grad-weight gives the step-loop kernel's bits") {
  uint32_t seed = 2200;
  for (const char* tile : {"", "k128_c16", "k64_c8", "k128_c8"}) {
    setenv("HEATNET_WSHORT_TILE", tile, 1);  // "": the defaults
    for (const ConvShape& s : kShapes) {
      INFO(describe(s) << " " << tile);
      Problem pr(s, seed += 10);
      CHECK(test::same_bits_as_legacy("HEATNET_CONV_WSHORT_LEGACY", [&] { return pr.grad_weight(); }));
      const std::vector<double> ref = test::ref_conv_grad_weight(s, test::to_double(pr.dy.to_vector<float>()),
                                                                 test::to_double(pr.x.to_vector<float>()));
      CHECK(test::rel_l2(pr.grad_weight(), ref) <= 1e-5);
    }
  }
  unsetenv("HEATNET_WSHORT_TILE");
  // One split of 4 rows of 4 vec4s over 2 images (rows and images wrapping inside the slice).
  setenv("HEATNET_WGRAD_GROUPS", "1", 1);
  {
    Problem pr({2, 16, 2, 16, 24, 1, 1}, 2290);
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_WSHORT_LEGACY", [&] { return pr.grad_weight(); }));
  }
  unsetenv("HEATNET_WGRAD_GROUPS");
  // Batch chunks of one image, each chunk's slice added to the previous ones (ACCUMULATE).
  test::SmallChunks small(8192);
  Problem pr({3, 32, 8, 8, 32, 1, 1}, 2300);
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_WSHORT_LEGACY", [&] { return pr.grad_weight(); }));
  // Repeatable.
  CHECK(pr.grad_weight() == pr.grad_weight());
}

// Grad-input reducing over exactly 128 channels (the forward's K), outputs in blocks of 128
// channels: ragged blocks (C = 64, 136, 8), rows of 8, 4, 3, 2 and 1 column vec4s (every column
// count the host picks), batches; more than 16 output cells each (fewer take RAW_W instead), and
// one with 16 (RAW_W); batch chunks.
TEST_CASE("conv2d cpu-device short 1x1 grad-input gives the channel-loop kernel's bits") {
  const std::vector<ConvShape> shapes = {
      {2, 64, 8, 32, 128, 1, 1}, {3, 136, 4, 16, 128, 1, 1}, {3, 32, 6, 12, 128, 1, 1},
      {3, 8, 8, 8, 128, 1, 1},   {5, 16, 4, 4, 128, 1, 1},   {1, 256, 8, 32, 128, 1, 1},
      {2, 16, 8, 8, 128, 1, 1},
  };
  uint32_t seed = 2400;
  for (const ConvShape& s : shapes) {
    INFO(describe(s));
    Problem pr(s, seed += 10);
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_DSHORT_LEGACY", [&] { return pr.grad_input(); }));
    const std::vector<double> ref =
        test::ref_conv_grad_input(s, test::to_double(pr.dy.to_vector<float>()), test::to_double(pr.w.to_vector<float>()));
    CHECK(test::rel_l2(pr.grad_input(), ref) <= 1e-5);
  }
  test::SmallChunks small(8192);
  Problem pr({6, 16, 4, 8, 128, 1, 1}, 2500);  // dy: 4096 floats an image
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_DSHORT_LEGACY", [&] { return pr.grad_input(); }));
}

// The round's switch brings back both old kernels (the same bits).
TEST_CASE("conv2d cpu-device tenth round switch gives the old kernels' bits") {
  Problem wg({1, 64, 8, 8, 80, 1, 1}, 2600), gi({1, 32, 8, 32, 128, 1, 1}, 2610);
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_ROUND10_LEGACY", [&] { return wg.grad_weight(); }));
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_ROUND10_LEGACY", [&] { return gi.grad_input(); }));
}
