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
#include "heatnet/ops/loss.hpp"
#include "heatnet/ops/optim.hpp"
#include "heatnet/ops/pooling.hpp"
#include "heatnet/ops/reduce.hpp"
#include "heatnet/ops/resize.hpp"
#include "heatnet/ops/softmax.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/cross_entropy_runs.hpp"
#include "support/tensor_values.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
bool same_bits(const std::function<std::vector<float>()>& run) { return same_bits_as_legacy("HEATNET_TEXEL_LEGACY", run); }
}  // namespace

TEST_CASE("per-channel sums through texel views keep their bits") {
  // {2, 3, 64, 64}, {3, 2, 32, 128}: whole 4096-float planes, batch norm's (block, channel,
  // sample) grid kernels (without small chunks) and the channel-group ones (with them);
  // {2, 4, 8, 16}, {2, 3, 12, 20}, {2, 2, 48, 100}: planes of whole vec4s under or past 4096
  // floats, its 64-vec4 rows grid.
  const Shape shapes[] = {{3, 5, 7, 9},    {2, 4, 8, 16},    {1, 3, 64, 64},   {4, 2, 1, 5},
                          {2, 3, 64, 64},  {3, 2, 32, 128},  {2, 3, 12, 20},   {2, 2, 48, 100}};
  uint32_t seed = 1300;
  for (int chunks : {0, 1})
    for (const Shape& s : shapes) {
      INFO("shape " << shape_string(s) << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(s[2] * s[3]) * 5 / 2 : 0);  // windows of two planes
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      Tensor dy = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      Tensor w = Tensor::from<float>({s[1]}, random_floats(size_t(s[1]), seed++));
      Tensor b = Tensor::from<float>({s[1]}, random_floats(size_t(s[1]), seed++));
      auto bn = [&] {
        ops::BatchNormResult r = ops::batch_norm_train(x, w, b, {}, {});
        ops::BatchNormGrads g = ops::batch_norm_backward(dy, x, w, r.saved_mean, r.saved_invstd);
        return joined({r.output, r.saved_mean, r.saved_invstd, g.grad_input, g.grad_weight, g.grad_bias});
      };
      auto sums = [&] { return joined({ops::sum_per_channel(x), ops::prelu_backward(dy, x, w).grad_weight}); };
      CHECK(same_bits(bn));
      CHECK(same_bits(sums));
      // The sixth round's kernels (four strands a lane, one read of dy, the grid apply) against the fifth's.
      CHECK(same_bits_as_legacy("HEATNET_TEXEL_ROUND6_LEGACY", bn));
      CHECK(same_bits_as_legacy("HEATNET_TEXEL_ROUND6_LEGACY", sums));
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
                          Case{{1, 2, 5, 7}, 11, 13, false}, Case{{2, 2, 33, 16}, 66, 32, false},
                          // exact x2 (the one-pass backward and forward kernels): one vec4 wide, one row high, wider
                          Case{{1, 1, 1, 4}, 2, 8, false}, Case{{3, 2, 5, 4}, 10, 8, false}, Case{{1, 3, 16, 64}, 32, 128, false}}) {
      INFO("resize " << shape_string(c.in) << " -> " << c.oh << "x" << c.ow << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(c.oh * ((c.ow + 3) / 4 * 4)) * 5 / 2 : 0);
      Tensor x = Tensor::from<float>(c.in, random_floats(size_t(shape_numel(c.in)), seed++));
      const Shape os{c.in[0], c.in[1], c.oh, c.ow};
      Tensor dy = Tensor::from<float>(os, random_floats(size_t(shape_numel(os)), seed++));
      auto resize = [&] {
        return joined({ops::resize_bilinear(x, c.oh, c.ow, c.align), ops::resize_bilinear_backward(dy, c.in, c.align)});
      };
      CHECK(same_bits(resize));
      CHECK(same_bits_as_legacy("HEATNET_TEXEL_ROUND6_LEGACY", resize));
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

TEST_CASE("activations through texel views keep their bits") {
  uint32_t seed = 1600;
  for (int chunks : {0, 1})
    // {2, 3, 64, 64}: per-channel PReLU's (block, channel, sample) grid (without small chunks).
    for (Shape s : {Shape{2, 3, 8, 12}, Shape{3, 5, 7}, Shape{1, 2, 1, 4}, Shape{2, 4, 5, 4}, Shape{2, 3, 64, 64}}) {
      INFO("shape " << shape_string(s) << " small chunks " << chunks);
      const uint64_t plane = uint64_t(shape_numel(s) / (s[0] * s[1]));
      SmallChunks small(chunks ? plane * 5 / 2 : 0);  // windows of two and a half planes
      std::vector<float> xv = random_floats(size_t(shape_numel(s)), seed++);
      xv[0] = 0.0f, xv[1] = -0.0f;  // the x > 0 edge
      Tensor x = Tensor::from<float>(s, xv);
      Tensor dy = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      Tensor wc = Tensor::from<float>({s[1]}, random_floats(size_t(s[1]), seed++));
      Tensor w1 = Tensor::from<float>({1}, {0.25f});
      auto run = [&] {
        return joined({ops::relu(x), ops::relu_backward(dy, x), ops::leaky_relu(x, 0.1f),
                       ops::leaky_relu_backward(dy, x, 0.1f), ops::prelu(x, wc), ops::prelu(x, w1),
                       ops::prelu_backward(dy, x, wc).grad_input, ops::prelu_backward(dy, x, w1).grad_input});
      };
      CHECK(same_bits(run));
      CHECK(same_bits_as_legacy("HEATNET_TEXEL_ROUND6_LEGACY", run));
    }
}

TEST_CASE("optimiser steps through texel views keep their bits") {
  uint32_t seed = 1700;
  for (int64_t n : {int64_t(4096), int64_t(37), int64_t(12)}) {
    INFO("parameters " << n);
    const std::vector<float> p0 = random_floats(size_t(n), seed++);
    std::vector<std::vector<float>> gs;
    for (int k = 0; k < 3; ++k) gs.push_back(random_floats(size_t(n), seed++));
    // Three steps of each rule from the same start (the states' first and later steps).
    auto steps = [&](auto&& one) {
      Tensor p = Tensor::from<float>({n}, p0);
      for (const auto& g : gs) one(p, Tensor::from<float>({n}, g));
      return p.to_vector<float>();
    };
    CHECK(same_bits([&] {
      std::vector<float> v;
      auto add = [&](const std::vector<float>& part) { v.insert(v.end(), part.begin(), part.end()); };
      for (const ops::SgdOptions& o : {ops::SgdOptions{0.1f, 0, 0, 0, false}, ops::SgdOptions{0.1f, 0.9f, 0.1f, 0.01f, false},
                                        ops::SgdOptions{0.1f, 0.9f, 0, 0.01f, true}}) {
        ops::SgdState st;
        add(steps([&](Tensor& p, const Tensor& g) { ops::sgd_step(p, g, st, o); }));
        if (st.momentum_buffer.defined()) add(st.momentum_buffer.to_vector<float>());
      }
      for (const ops::RmspropOptions& o : {ops::RmspropOptions{}, ops::RmspropOptions{0.01f, 0.9f, 1e-6f, 0.01f, 0.5f, true}}) {
        ops::RmspropState st;
        add(steps([&](Tensor& p, const Tensor& g) { ops::rmsprop_step(p, g, st, o); }));
        add(st.square_avg.to_vector<float>());
      }
      for (const ops::AdamOptions& o : {ops::AdamOptions{}, ops::AdamOptions{1e-2f, 0.8f, 0.99f, 1e-6f, 0.1f, true, false},
                                         ops::AdamOptions{1e-2f, 0.9f, 0.999f, 1e-8f, 0.05f, false, true}}) {
        ops::AdamState st;
        add(steps([&](Tensor& p, const Tensor& g) { ops::adam_step(p, g, st, o); }));
        add(joined({st.exp_avg, st.exp_avg_sq}));
        if (st.max_exp_avg_sq.defined()) add(st.max_exp_avg_sq.to_vector<float>());
      }
      return v;
    }));
  }
}

TEST_CASE("softmax and cross entropy through texel views keep their bits") {
  uint32_t seed = 1800;
  // C <= 12 and <= 16 take the register-kept quad kernels; odd inner and C = 17 the others.
  for (Shape s : {Shape{2, 9, 4, 12}, Shape{1, 14, 8, 4}, Shape{2, 3, 5, 7}, Shape{1, 17, 2, 4}}) {
    INFO("shape " << shape_string(s));
    const int64_t pixels = s[0] * s[2] * s[3];
    std::vector<float> xv = random_floats(size_t(shape_numel(s)), seed++);
    for (float& v : xv) v *= 6.0f;
    Tensor x = Tensor::from<float>(s, xv);
    std::vector<int32_t> lv(static_cast<size_t>(pixels));
    for (size_t i = 0; i < lv.size(); ++i) lv[i] = i % 7 == 3 ? 255 : int32_t((i * 5) % size_t(s[1]));
    Tensor labels = Tensor::from<int32_t>({s[0], s[2], s[3]}, lv);
    std::vector<float> wv = random_floats(size_t(pixels), seed++);
    for (float& v : wv) v = 1.0f + 0.5f * v;
    Tensor w = Tensor::from<float>({s[0], s[2], s[3]}, wv);
    Tensor g = Tensor::from<float>({1}, {0.7f});
    CHECK(same_bits([&] {
      std::vector<float> v = joined({ops::softmax(x), ops::log_softmax(x)});
      const std::vector<float> ce = cross_entropy_every_mode(g, x, labels, w);
      v.insert(v.end(), ce.begin(), ce.end());
      return v;
    }));
  }
}

TEST_CASE("many texel views in multi-view dispatches keep their bits") {
  // 1200 live parameters of 16 floats with their gradients and states make 4800 views: the
  // stream drops its view cache (4096) between dispatches, never inside one.
  std::vector<std::vector<float>> p0, g0;
  for (uint32_t i = 0; i < 1200; ++i) p0.push_back(random_floats(16, 1900 + i)), g0.push_back(random_floats(16, 3900 + i));
  CHECK(same_bits([&] {
    std::vector<Tensor> ps, gs;
    std::vector<ops::AdamState> states(p0.size());
    for (size_t i = 0; i < p0.size(); ++i) {
      ps.push_back(Tensor::from<float>({16}, p0[i]));
      gs.push_back(Tensor::from<float>({16}, g0[i]));
      ops::adam_step(ps.back(), gs.back(), states[i], {});
    }
    std::vector<float> v;
    for (const Tensor& p : ps) {
      auto part = p.to_vector<float>();
      v.insert(v.end(), part.begin(), part.end());
    }
    return v;
  }));
}

TEST_CASE("flat sums through texel views keep their bits") {
  uint32_t seed = 5200;
  // Whole groups (2048), a partial one alone and after whole ones, several tree levels.
  // 2048 * 3 + 8, 2048 * 2049 + 4: whole vec4s, the four-strands-a-lane kernel with a tail.
  for (int64_t n : {int64_t(2048 * 5), int64_t(37), int64_t(2048 * 3 + 5), int64_t(2048 * 2049 + 1),
                    int64_t(2048 * 3 + 8), int64_t(2048 * 2049 + 4)}) {
    INFO("elements " << n);
    Tensor x = Tensor::from<float>({n}, random_floats(size_t(n), seed++));
    auto sums = [&] { return joined({ops::sum(x), ops::mean(x), ops::sum_squares(x)}); };
    CHECK(same_bits(sums));
    CHECK(same_bits_as_legacy("HEATNET_TEXEL_ROUND6_LEGACY", sums));
  }
}
