// The ninth memory-bandwidth round's kernels give the bits of the kernels they replace
// (HEATNET_MEM9_LEGACY=1) where they add the same values in the same order: odd sizes (which
// keep the old kernels), plane chunks whose windows start mid-texel, and the benchmark's shapes
// in small. Their double references are in the ops' own tests.
#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include "heatnet/ops/image_filters.hpp"
#include "heatnet/ops/loss.hpp"
#include "heatnet/ops/pooling.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/cross_entropy_runs.hpp"
#include "support/tensor_values.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
bool same_bits(const std::function<std::vector<float>()>& run) { return same_bits_as_legacy("HEATNET_MEM9_LEGACY", run); }
}  // namespace

TEST_CASE("adaptive average pooling through texel views keeps its bits") {
  struct Case {
    Shape shape;
    int oh, ow;
  };
  const Case cases[] = {{{2, 3, 13, 17}, 6, 6}, {{2, 3, 12, 20}, 6, 6}, {{4, 5, 32, 128}, 6, 6},
                        {{1, 2, 5, 8}, 7, 3},   {{2, 2, 16, 4}, 3, 5},  {{3, 4, 9, 12}, 3, 2}};
  uint32_t seed = 9100;
  for (int chunks : {0, 1})
    for (const Case& c : cases) {
      INFO("shape " << shape_string(c.shape) << " to " << c.oh << "x" << c.ow << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(c.shape[2] * c.shape[3]) * 5 / 2 : 0);  // windows of two planes
      Tensor x = Tensor::from<float>(c.shape, random_floats(size_t(shape_numel(c.shape)), seed++));
      CHECK(same_bits([&] { return ops::adaptive_avg_pool2d(x, c.oh, c.ow).to_vector<float>(); }));
    }
}

TEST_CASE("cross entropy with the channel count compiled in and its denominator from the labels keeps its bits") {
  // C = 9, 3, 16, 12 at pixel counts that are whole sum groups (2048, 4096: the denominator from
  // the labels) and not (192); odd inner and C = 17 keep the old kernels.
  uint32_t seed = 9200;
  for (Shape s : {Shape{2, 9, 32, 32}, Shape{1, 3, 64, 64}, Shape{2, 16, 16, 64}, Shape{2, 12, 4, 24}, Shape{2, 3, 5, 7},
                  Shape{1, 17, 32, 64}}) {
    INFO("shape " << shape_string(s));
    const int64_t pixels = s[0] * s[2] * s[3];
    std::vector<float> xv = random_floats(size_t(shape_numel(s)), seed++);
    for (float& v : xv) v *= 6.0f;
    Tensor x = Tensor::from<float>(s, xv);
    std::vector<int32_t> lv(static_cast<size_t>(pixels));
    // Ignored (255), out-of-range (-1, C) and counted labels.
    for (size_t i = 0; i < lv.size(); ++i)
      lv[i] = i % 7 == 3 ? 255 : i % 11 == 5 ? -1 : i % 13 == 2 ? int32_t(s[1]) : int32_t((i * 5) % size_t(s[1]));
    Tensor labels = Tensor::from<int32_t>({s[0], s[2], s[3]}, lv);
    std::vector<float> wv = random_floats(size_t(pixels), seed++);
    for (float& v : wv) v = 1.0f + 0.5f * v;
    Tensor w = Tensor::from<float>({s[0], s[2], s[3]}, wv);
    Tensor g = Tensor::from<float>({1}, {0.7f});
    CHECK(same_bits([&] { return cross_entropy_every_mode(g, x, labels, w); }));
  }
}

TEST_CASE("the fused filters' border row tiles without the x fold and the two-load x fold keep their bits") {
  // Heights with border row tiles above and below interior ones (and none between), widths with
  // interior blocks (and one vec4 wide: every lane folds x), every border.
  const Shape shapes[] = {{1, 3, 37, 132}, {2, 1, 70, 68}, {1, 2, 9, 4}, {1, 1, 33, 16}, {1, 2, 256, 64}};
  uint32_t seed = 9300;
  for (const Shape& s : shapes)
    for (ops::Border b : {ops::Border::Zero, ops::Border::Replicate, ops::Border::Reflect101}) {
      INFO("shape " << shape_string(s) << " border " << int(b));
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      CHECK(same_bits([&] {
        return joined({ops::sobel(x, ops::Axis::X, b), ops::sobel(x, ops::Axis::Y, b),
                       ops::central_difference(x, ops::Axis::X, b), ops::gaussian_blur(x, 3, 0.0, b),
                       ops::gaussian_blur(x, 5, 1.0, b)});
      }));
    }
}
