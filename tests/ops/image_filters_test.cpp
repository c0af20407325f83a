// Separable filters (Sobel, central differences, Gaussian blur) and their adjoints, every border.
#include <catch2/catch.hpp>

#include "heatnet/ops/image_filters.hpp"
#include "support/op_check.hpp"
#include "support/reference_losses.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;
using ops::Axis;
using ops::Border;

namespace {
// The reference of a two-pass separable filter: `first` along a1, then `second` along a2.
ref::Vec separable(const ref::Vec& x, const ref::Vec& first, int a1, const ref::Vec& second, int a2, const Shape& s,
                   int border, bool adjoint) {
  size_t P = size_t(s[0] * s[1]), H = size_t(s[2]), W = size_t(s[3]);
  if (!adjoint) return ref::filter1d(ref::filter1d(x, first, P, H, W, a1, border, false), second, P, H, W, a2, border, false);
  return ref::filter1d(ref::filter1d(x, second, P, H, W, a2, border, true), first, P, H, W, a1, border, true);
}
const Shape kShapes[] = {{1, 2, 5, 7}, {2, 3, 1, 6}, {1, 1, 13, 2}, {2, 1, 17, 19}};
const Border kBorders[] = {Border::Zero, Border::Replicate, Border::Reflect101};
}  // namespace

TEST_CASE("sobel and central differences match the reference, forward and adjoint") {
  uint32_t seed = 300;
  for (const Shape& s : kShapes)
    for (Border b : kBorders)
      for (Axis axis : {Axis::X, Axis::Y}) {
        INFO("shape " << shape_string(s) << " border " << int(b) << " axis " << int(axis));
        auto xv = random_floats(size_t(shape_numel(s)), seed++);
        auto gv = random_floats(xv.size(), seed++);
        Tensor x = Tensor::from<float>(s, xv), g = Tensor::from<float>(s, gv);
        int a = axis == Axis::Y, o = 1 - a, bi = int(b);
        ref::Vec deriv{-1, 0, 1}, smooth{1, 2, 1}, central{-0.5, 0, 0.5};
        CHECK(rel_l2(ops::sobel(x, axis, b).to_vector<float>(), separable(to_double(xv), smooth, o, deriv, a, s, bi, false)) <= 1e-5);
        CHECK(rel_l2(ops::sobel_backward(g, axis, b).to_vector<float>(), separable(to_double(gv), smooth, o, deriv, a, s, bi, true)) <= 1e-5);
        size_t P = size_t(s[0] * s[1]), H = size_t(s[2]), W = size_t(s[3]);
        CHECK(rel_l2(ops::central_difference(x, axis, b).to_vector<float>(), ref::filter1d(to_double(xv), central, P, H, W, a, bi, false)) <= 1e-5);
        CHECK(rel_l2(ops::central_difference_backward(g, axis, b).to_vector<float>(), ref::filter1d(to_double(gv), central, P, H, W, a, bi, true)) <= 1e-5);
      }
}

TEST_CASE("gaussian blur with 51 taps and small kernels, forward and adjoint") {
  struct Case { int ksize; double sigma; };
  uint32_t seed = 400;
  for (Case c : {Case{51, 3.0}, Case{5, 0.0}, Case{9, 1.7}, Case{7, -1}})
    for (Border b : kBorders)
      for (const Shape& s : {Shape{1, 2, 9, 11}, Shape{1, 1, 40, 33}}) {
        INFO("ksize " << c.ksize << " sigma " << c.sigma << " border " << int(b) << " shape " << shape_string(s));
        auto xv = random_floats(size_t(shape_numel(s)), seed++);
        Tensor x = Tensor::from<float>(s, xv);
        auto k = ops::gaussian_kernel(c.ksize, c.sigma);
        CHECK(rel_l2(ops::gaussian_blur(x, c.ksize, c.sigma, b).to_vector<float>(), separable(to_double(xv), k, 0, k, 1, s, int(b), false)) <= 1e-5);
        CHECK(rel_l2(ops::gaussian_blur_backward(x, c.ksize, c.sigma, b).to_vector<float>(), separable(to_double(xv), k, 0, k, 1, s, int(b), true)) <= 1e-5);
      }
}

TEST_CASE("gaussian_kernel follows cv::getGaussianKernel") {
  auto k5 = ops::gaussian_kernel(5, 0);
  CHECK(k5 == std::vector<double>{0.0625, 0.25, 0.375, 0.25, 0.0625});
  auto k = ops::gaussian_kernel(51, 3.0);
  double total = 0;
  for (double v : k) total += v;
  CHECK(total == Approx(1.0).epsilon(1e-12));
  CHECK(k[25] / k[24] == Approx(std::exp(1.0 / 18.0)).epsilon(1e-12));
  // sigma <= 0 beyond the tables: 0.3 ((9 - 1) / 2 - 1) + 0.8 = 1.7.
  CHECK(ops::gaussian_kernel(9, 0) == ops::gaussian_kernel(9, 1.7));
  REQUIRE_THROWS_WITH(ops::gaussian_kernel(4, 1), Catch::Matchers::Contains("odd"));
}

TEST_CASE("the reference adjoint is the transpose of the reference filter (finite differences)") {
  Shape s{1, 1, 4, 5};
  auto x = to_double(random_floats(20, 501)), g = to_double(random_floats(20, 502));
  ref::Vec k{0.1, -0.4, 0.3, 0.7, -0.2};  // wider than the 4-pixel columns: folded borders
  for (int border = 0; border < 3; ++border)
    for (int axis = 0; axis < 2; ++axis) {
      auto f = [&](const ref::Vec& v) { return ref::filter1d(v, k, 1, 4, 5, axis, border, false); };
      CHECK(rel_l2(ref::filter1d(g, k, 1, 4, 5, axis, border, true), finite_difference_grad(f, x, g)) <= 1e-6);
    }
}

TEST_CASE("filter1d refuses an even number of taps") {
  REQUIRE_THROWS_WITH(ops::filter1d(Tensor::zeros({1, 1, 3, 3}), {1, 1}, Axis::X, Border::Zero), Catch::Matchers::Contains("odd"));
}

TEST_CASE("filter1d refuses a filter beyond llvmpipe's loop limit") {
  // Radius 200 on lines of 300: a pixel near the middle receives both borders' folded taps,
  // about 2 x 20,100 loop trips with a fold each (~80k), which llvmpipe silently cut short.
  std::vector<float> taps(401, 0.0f);
  REQUIRE_THROWS_WITH(ops::filter1d_adjoint(Tensor::zeros({1, 1, 4, 300}), taps, Axis::X, Border::Reflect101),
                      Catch::Matchers::Contains("filter1d_adjoint") && Catch::Matchers::Contains("loop limit"));
  // 51 taps (HeatNet's blur) run.
  CHECK(ops::filter1d_adjoint(Tensor::zeros({1, 1, 4, 650}), std::vector<float>(51, 0.0f), Axis::X, Border::Reflect101).numel() == 2600);
}

TEST_CASE("the vec4 filter kernels (widths a multiple of 4) match the reference at every border") {
  // Heights not a multiple of the 16-row tiles, widths past and below the 32-column blocks,
  // filters wider than the image (folded borders), one-row and one-column-block images. The
  // fused 3x1, 3x3 and 5x5 pass (Sobel, central difference x, blur 3 and 5): images two rows
  // high (shorter than the 5 taps), two vec4s wide (no interior blocks), one row past a tile,
  // and interior tiles between border ones.
  const Shape shapes[] = {{1, 2, 9, 12}, {2, 1, 37, 68}, {1, 1, 1, 4}, {1, 3, 20, 4}, {1, 1, 70, 132},
                          {1, 1, 2, 8}, {1, 2, 50, 20}, {1, 1, 33, 16}, {1, 1, 3, 12}};
  struct Case { int ksize; double sigma; };
  uint32_t seed = 700;
  for (const Shape& s : shapes)
    for (Border b : kBorders) {
      INFO("shape " << shape_string(s) << " border " << int(b));
      auto xv = random_floats(size_t(shape_numel(s)), seed++);
      Tensor x = Tensor::from<float>(s, xv);
      const int bi = int(b);
      size_t P = size_t(s[0] * s[1]), H = size_t(s[2]), W = size_t(s[3]);
      for (Axis axis : {Axis::X, Axis::Y}) {
        int a = axis == Axis::Y, o = 1 - a;
        ref::Vec deriv{-1, 0, 1}, smooth{1, 2, 1}, central{-0.5, 0, 0.5};
        CHECK(rel_l2(ops::sobel(x, axis, b).to_vector<float>(), separable(to_double(xv), smooth, o, deriv, a, s, bi, false)) <= 1e-5);
        CHECK(rel_l2(ops::central_difference(x, axis, b).to_vector<float>(), ref::filter1d(to_double(xv), central, P, H, W, a, bi, false)) <= 1e-5);
      }
      for (Case c : {Case{51, 3.0}, Case{5, 0.0}, Case{9, 1.7}, Case{7, -1}, Case{3, 0.0}}) {
        INFO("ksize " << c.ksize);
        auto k = ops::gaussian_kernel(c.ksize, c.sigma);
        CHECK(rel_l2(ops::gaussian_blur(x, c.ksize, c.sigma, b).to_vector<float>(), separable(to_double(xv), k, 0, k, 1, s, bi, false)) <= 1e-5);
      }
      // A single 1-D filter of 13 asymmetric taps, both axes.
      std::vector<float> taps(13);
      for (size_t i = 0; i < taps.size(); ++i) taps[i] = float(i % 5) - 1.5f;
      ref::Vec kd(taps.begin(), taps.end());
      for (int a = 0; a < 2; ++a)
        CHECK(rel_l2(ops::filter1d(x, taps, a ? Axis::Y : Axis::X, b).to_vector<float>(), ref::filter1d(to_double(xv), kd, P, H, W, a, bi, false)) <= 1e-5);
    }
}

TEST_CASE("the texel-buffer filter kernels give the storage-buffer kernels' bits") {
  // HEATNET_TEXEL_LEGACY=1 reads the input as a storage buffer: the same taps in the same
  // order, so the same bits, for the fused 3x1/3x3/5x5 pass, both vec4 1-D passes (51 taps: border
  // blocks and row tiles on both sides of interior ones) and every border; odd planes, a height
  // past a tile, a width of one vec4.
  const Shape shapes[] = {{1, 3, 37, 132}, {2, 1, 70, 68}, {1, 2, 9, 4}, {1, 1, 33, 16}};
  uint32_t seed = 900;
  for (const Shape& s : shapes)
    for (Border b : kBorders) {
      INFO("shape " << shape_string(s) << " border " << int(b));
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      for (Axis a : {Axis::X, Axis::Y}) {
        CHECK(same_bits_as_legacy("HEATNET_TEXEL_LEGACY", [&] { return ops::sobel(x, a, b).to_vector<float>(); }));
        CHECK(same_bits_as_legacy("HEATNET_TEXEL_LEGACY",
                                  [&] { return ops::central_difference(x, a, b).to_vector<float>(); }));
      }
      for (int k : {3, 5, 51})
        CHECK(same_bits_as_legacy("HEATNET_TEXEL_LEGACY",
                                  [&] { return ops::gaussian_blur(x, k, k == 51 ? 8.0 : 0.0, b).to_vector<float>(); }));
    }
}

TEST_CASE("the padded many-tap x pass gives the border kernels' bits") {
  // From 6 tap quads on, the x pass pads its rows (pad_x_quads.comp) and runs every block as an
  // interior one; HEATNET_FILTER_PAD_LEGACY=1 runs the border blocks through -DBORDER. The same
  // taps in the same order: the same bits. Widths: a block and a half (the right block past the
  // row), a single vec4 (folds only), interior blocks between border ones, every border; both
  // input kinds (68 wide: texel views; the 4-wide storage-buffer rows also go through them).
  const Shape shapes[] = {{1, 3, 7, 132}, {2, 1, 5, 48}, {1, 2, 3, 4}, {1, 1, 9, 68}};
  uint32_t seed = 1100;
  for (const Shape& s : shapes)
    for (Border b : kBorders) {
      INFO("shape " << shape_string(s) << " border " << int(b));
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      std::vector<float> taps(25);  // 7 quads, asymmetric
      for (size_t i = 0; i < taps.size(); ++i) taps[i] = float(i % 7) - 2.5f;
      CHECK(same_bits_as_legacy("HEATNET_FILTER_PAD_LEGACY",
                                [&] { return ops::filter1d(x, taps, Axis::X, b).to_vector<float>(); }));
      CHECK(same_bits_as_legacy("HEATNET_FILTER_PAD_LEGACY",
                                [&] { return ops::gaussian_blur(x, 51, 8.0, b).to_vector<float>(); }));
    }
}
