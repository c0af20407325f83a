// Bilinear resize (align_corners false/true, sizes and scale factors) forward and backward
// against the double reference of PyTorch's upsample_bilinear2d; reference gradients against
// finite differences.
#include <catch2/catch.hpp>

#include "heatnet/error.hpp"
#include "heatnet/ops/resize.hpp"
#include "small_chunks.hpp"
#include "support/test_helpers.hpp"
#include "support/op_check.hpp"
#include "support/reference_nn.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {

// scale > 0: resize by that factor on both axes, else to oh x ow.
void check(const Shape& shape, int oh, int ow, bool align, uint32_t seed, double scale = 0) {
  const int planes = int(shape[0] * shape[1]), H = int(shape[2]), W = int(shape[3]);
  auto x = random_floats(size_t(shape_numel(shape)), seed);
  Tensor tx = Tensor::from(shape, x);
  Tensor y = scale > 0 ? ops::resize_bilinear_scale(tx, scale, scale, align) : ops::resize_bilinear(tx, oh, ow, align);
  REQUIRE(y.shape() == Shape{shape[0], shape[1], oh, ow});
  auto dy = random_floats(size_t(planes * oh * ow), seed + 1);
  Tensor dx = ops::resize_bilinear_backward(Tensor::from(y.shape(), dy), shape, align, scale, scale);
  INFO("shape " << shape_string(shape) << " -> " << oh << "x" << ow << " align_corners " << align << " scale " << scale);
  CHECK(rel_l2(y.to_vector<float>(), ref::bilinear(to_double(x), planes, H, W, oh, ow, align, scale, scale)) <= 1e-5);
  CHECK(rel_l2(dx.to_vector<float>(),
               ref::bilinear_backward(to_double(dy), planes, H, W, oh, ow, align, scale, scale)) <= 1e-5);
}

}  // namespace

TEST_CASE("bilinear resize to a size, align_corners=false") {
  check({2, 3, 5, 7}, 10, 14, false, 1);  // x2 up
  check({2, 3, 5, 7}, 3, 4, false, 2);    // down
  check({1, 2, 6, 5}, 8, 3, false, 3);    // up one axis, down the other
  check({1, 2, 5, 7}, 1, 1, false, 4);
  check({1, 3, 1, 1}, 4, 5, false, 5);    // the pyramid-pooling case: a 1x1 bin upsampled
  check({1, 2, 3, 6}, 25, 41, false, 6);  // large odd factors
  check({2, 3, 6, 8}, 12, 16, false, 7);  // widths of whole vec4s: the vec4 backward
  check({1, 2, 5, 12}, 9, 4, false, 8);
}

TEST_CASE("bilinear resize to a size, align_corners=true") {
  check({2, 3, 5, 7}, 10, 14, true, 11);
  check({2, 3, 5, 7}, 3, 4, true, 12);
  check({1, 2, 6, 5}, 1, 3, true, 13);  // a single output row maps to row 0
  check({1, 2, 1, 4}, 3, 9, true, 14);
  check({1, 1, 2, 3}, 19, 23, true, 15);
}

TEST_CASE("bilinear resize by a scale factor uses 1/scale as PyTorch does") {
  check({2, 3, 5, 7}, 10, 14, false, 21, 2.0);
  check({1, 2, 5, 7}, 8, 11, false, 22, 1.7);  // 1/1.7, not 5/8
  check({1, 2, 9, 8}, 4, 4, false, 23, 0.5);
  check({1, 2, 5, 7}, 8, 11, true, 24, 1.7);   // align_corners ignores the factor
}

TEST_CASE("the one-pass upsampling gives the two-pass kernels' bits") {
  // Vec4 widths upsampled on both axes take bilinear_forward_fused.comp unless
  // HEATNET_RESIZE_LEGACY=1: several 16-row bands, a last partial band, equal widths or heights,
  // one-row inputs, both corner modes and a scale factor.
  struct Case { Shape in; int oh, ow; bool align; double scale; };
  const Case cases[] = {{{2, 3, 6, 8}, 12, 16, false, 0}, {{1, 2, 17, 12}, 40, 36, false, 0},
                        {{1, 2, 5, 4}, 11, 4, true, 0},   {{1, 1, 1, 4}, 3, 8, false, 0},
                        {{1, 2, 9, 8}, 9, 20, true, 0},   {{1, 2, 5, 8}, 12, 20, false, 2.5},
                        {{2, 2, 33, 16}, 66, 32, true, 0}};
  uint32_t seed = 41;
  for (const Case& c : cases) {
    INFO("shape " << shape_string(c.in) << " -> " << c.oh << "x" << c.ow << " align_corners " << c.align);
    check(c.in, c.oh, c.ow, c.align, seed, c.scale);
    Tensor x = Tensor::from(c.in, random_floats(size_t(shape_numel(c.in)), seed++));
    auto run = [&] {
      return (c.scale > 0 ? ops::resize_bilinear_scale(x, c.scale, c.scale, c.align)
                          : ops::resize_bilinear(x, c.oh, c.ow, c.align)).to_vector<float>();
    };
    CHECK(same_bits_as_legacy("HEATNET_RESIZE_LEGACY", run));
  }
}

TEST_CASE("bilinear resize runs in plane chunks") {
  SmallChunks small(512);
  check({3, 4, 9, 11}, 18, 22, false, 31);
  check({3, 4, 9, 11}, 5, 6, true, 32);
  check({3, 4, 9, 12}, 18, 24, false, 33);
  check({3, 4, 9, 12}, 7, 8, true, 34);
}

TEST_CASE("the bilinear reference gradient agrees with finite differences") {
  for (bool align : {false, true}) {
    const int planes = 2, H = 4, W = 5, OH = 7, OW = 3;
    auto x = to_double(random_floats(size_t(planes * H * W), 41));
    auto dy = to_double(random_floats(size_t(planes * OH * OW), 42));
    auto f = finite_difference_grad([&](const ref::Vec& v) { return ref::bilinear(v, planes, H, W, OH, OW, align); },
                                    x, dy);
    CHECK(rel_l2(ref::bilinear_backward(dy, planes, H, W, OH, OW, align), f) <= 1e-6);
  }
}

TEST_CASE("bilinear resize validates its arguments") {
  CHECK_THROWS_AS(ops::resize_bilinear(Tensor::zeros({2, 4, 4}), 2, 2), Error);
  CHECK_THROWS_WITH(ops::resize_bilinear(Tensor::zeros({1, 1, 4, 4}), 0, 2), Catch::Contains("positive"));
  CHECK_THROWS_AS(ops::resize_bilinear_backward(Tensor::zeros({1, 2, 8, 8}), {1, 3, 4, 4}), Error);
}

// llvmpipe ends an invocation's loops after 65,535 iterations: the one-pass gather for
// 1x1 -> 200x400 visited 200 rows of 400 columns (80,200 trips) and was silently cut short.
// The separable passes loop over one axis each, so only a very long axis is refused.
TEST_CASE("resize_bilinear_backward refuses a gradient beyond llvmpipe's loop limit") {
  Tensor g = Tensor::zeros({1, 1, 1, 40000});
  REQUIRE_THROWS_WITH(ops::resize_bilinear_backward(g, {1, 1, 1, 1}, false),
                      Catch::Matchers::Contains("resize_bilinear_backward") && Catch::Matchers::Contains("loop limit"));
  auto big = ops::resize_bilinear_backward(Tensor::full({1, 1, 200, 400}, 1.0f), {1, 1, 1, 1}, false).to_vector<float>();
  CHECK(big[0] == Approx(200.0 * 400.0));
  // The PSP head's largest case at 650x1920 input, 1x1 bins to 82x240, still runs.
  auto v = ops::resize_bilinear_backward(Tensor::full({1, 1, 82, 240}, 1.0f), {1, 1, 1, 1}, false).to_vector<float>();
  CHECK(v[0] == Approx(82.0 * 240.0));
}

