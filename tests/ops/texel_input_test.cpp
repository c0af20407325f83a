// The -DTEXEL kernels (inputs through storage texel views, ops/texel_input.hpp) give the bits of
// the storage-buffer kernels they replace (HEATNET_TEXEL_LEGACY=1): the same values in the same
// sums. Odd sizes (which keep the storage-buffer kernels), plane chunks whose windows start
// mid-texel, and the shapes the vec4 kernels take. The double references of these ops are in
// their own tests.
#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include "heatnet/ops/activation.hpp"
#include "heatnet/ops/batchnorm.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "heatnet/ops/pooling.hpp"
#include "heatnet/ops/resize.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
std::vector<float> joined(std::initializer_list<Tensor> ts) {
  std::vector<float> v;
  for (const Tensor& t : ts) {
    auto part = t.to_vector<float>();
    v.insert(v.end(), part.begin(), part.end());
  }
  return v;
}
bool same_bits(const std::function<std::vector<float>()>& run) { return same_bits_as_legacy("HEATNET_TEXEL_LEGACY", run); }
}  // namespace

TEST_CASE("per-channel sums through texel views keep their bits") {
  const Shape shapes[] = {{3, 5, 7, 9}, {2, 4, 8, 16}, {1, 3, 64, 64}, {4, 2, 1, 5}};
  uint32_t seed = 1300;
  for (int chunks : {0, 1})
    for (const Shape& s : shapes) {
      INFO("shape " << shape_string(s) << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(s[2] * s[3]) * 5 / 2 : 0);  // windows of two planes
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      Tensor dy = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      Tensor w = Tensor::from<float>({s[1]}, random_floats(size_t(s[1]), seed++));
      Tensor b = Tensor::from<float>({s[1]}, random_floats(size_t(s[1]), seed++));
      CHECK(same_bits([&] {
        ops::BatchNormResult r = ops::batch_norm_train(x, w, b, {}, {});
        ops::BatchNormGrads g = ops::batch_norm_backward(dy, x, w, r.saved_mean, r.saved_invstd);
        return joined({r.output, r.saved_mean, r.saved_invstd, g.grad_input, g.grad_weight, g.grad_bias});
      }));
      CHECK(same_bits([&] { return joined({ops::sum_per_channel(x), ops::prelu_backward(dy, x, w).grad_weight}); }));
    }
}

TEST_CASE("max pooling and bilinear resize through texel views keep their bits") {
  ops::Pool2d p;
  p.kernel_h = p.kernel_w = 3, p.stride_h = p.stride_w = 2, p.pad_h = p.pad_w = 1;
  uint32_t seed = 1400;
  for (int chunks : {0, 1}) {
    for (Shape s : {Shape{1, 3, 18, 16}, Shape{2, 2, 9, 24}, Shape{1, 2, 7, 10}}) {
      INFO("pool " << shape_string(s) << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(s[2] * s[3]) * 5 / 2 : 0);
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      CHECK(same_bits([&] {
        ops::MaxPoolResult r = ops::max_pool2d(x, p);
        std::vector<float> v = joined({r.output, ops::max_pool2d_backward(r.output, r.indices, s, p)});
        for (int32_t i : r.indices.to_vector<int32_t>()) v.push_back(float(i));
        return v;
      }));
    }
    struct Case { Shape in; int oh, ow; bool align; };
    for (const Case& c : {Case{{2, 3, 6, 8}, 12, 16, false}, Case{{1, 2, 17, 12}, 40, 36, true},
                          Case{{1, 2, 5, 7}, 11, 13, false}, Case{{2, 2, 33, 16}, 66, 32, false}}) {
      INFO("resize " << shape_string(c.in) << " -> " << c.oh << "x" << c.ow << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(c.oh * ((c.ow + 3) / 4 * 4)) * 5 / 2 : 0);
      Tensor x = Tensor::from<float>(c.in, random_floats(size_t(shape_numel(c.in)), seed++));
      const Shape os{c.in[0], c.in[1], c.oh, c.ow};
      Tensor dy = Tensor::from<float>(os, random_floats(size_t(shape_numel(os)), seed++));
      CHECK(same_bits([&] {
        return joined({ops::resize_bilinear(x, c.oh, c.ow, c.align), ops::resize_bilinear_backward(dy, c.in, c.align)});
      }));
    }
  }
}

TEST_CASE("elementwise add, sub, mul and affine through texel views keep their bits") {
  uint32_t seed = 1500;
  for (int chunks : {0, 1})
    for (Shape s : {Shape{2, 3, 8, 12}, Shape{3, 5, 7}, Shape{1, 1, 1, 4}}) {
      INFO("shape " << shape_string(s) << " small chunks " << chunks);
      SmallChunks small(chunks ? 36 : 0);  // windows that start mid-texel
      Tensor a = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      Tensor b = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      CHECK(same_bits([&] {
        return joined({ops::add(a, b), ops::sub(a, b), ops::mul(a, b), ops::scale(a, 0.3f), ops::add_scalar(a, -1.7f)});
      }));
    }
}
