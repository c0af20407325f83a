// conv2d on the cpu-device path, tenth round (1x1 layers): grad-weight over split slices of
// exactly 8 column-vec4 pairs with the loop turned round (cpu_wgrad_short) adds the same products
// in the same order as cpu_wgrad_wdv64w, so its bits (HEATNET_CONV_WSHORT_LEGACY=1 brings that
// back), and matches the double reference.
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
    {1, 16, 12, 12, 8, 1, 1}, {2, 32, 32, 32, 16, 1, 1}, {1, 8, 8, 8, 8, 1, 1},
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
  std::vector<float> grad_weight() const {
    return ops::conv2d_backward(dy, x, w, false, true, false, p, ConvPath::CpuDevice).grad_weight.to_vector<float>();
  }
};

}  // namespace

TEST_CASE("conv2d cpu-device short 1x1 grad-weight gives the step-loop kernel's bits") {
  uint32_t seed = 2200;
  for (const char* tile : {"k128_c16", "k32_c16", "k64_c8", "k32_c32"}) {
    setenv("HEATNET_WSHORT_TILE", tile, 1);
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
  // Batch chunks of one image, each chunk's slice added to the previous ones (ACCUMULATE).
  test::SmallChunks small(8192);
  Problem pr({3, 32, 8, 8, 32, 1, 1}, 2300);
  CHECK(test::same_bits_as_legacy("HEATNET_CONV_WSHORT_LEGACY", [&] { return pr.grad_weight(); }));
  // Repeatable.
  CHECK(pr.grad_weight() == pr.grad_weight());
}
