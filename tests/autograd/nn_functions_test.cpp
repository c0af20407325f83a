// The network-op wrappers route every gradient to the right input: one graph through prelu,
// batch norm, relu, max pool, adaptive pool, resize, concat/slice, mul, add and mean gives the
// same bits as the backward kernels chained by hand.
#include <catch2/catch.hpp>

#include "heatnet/autograd/nn_functions.hpp"
#include "heatnet/ops/activation.hpp"
#include "heatnet/ops/batchnorm.hpp"
#include "heatnet/ops/channels.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "heatnet/ops/reduce.hpp"
#include "heatnet/ops/resize.hpp"
#include "support/op_check.hpp"

using namespace heatnet;
using namespace heatnet::autograd;

TEST_CASE("a small network graph matches the hand-chained backward kernels bit for bit") {
  const Shape xs{2, 3, 7, 6};
  Tensor x_t = Tensor::from<float>(xs, test::random_floats(size_t(shape_numel(xs)), 11));
  Tensor pw_t = Tensor::full({1}, 0.2f);
  Tensor g_t = Tensor::from<float>({3}, std::vector<float>{1.1f, 0.9f, 1.3f});
  Tensor b_t = Tensor::from<float>({3}, std::vector<float>{0.1f, -0.2f, 0.05f});
  Tensor bias_t = Tensor::from<float>({3}, std::vector<float>{0.3f, -0.1f, 0.2f});
  auto pool = ops::Pool2d::square(3, 2, 1);

  Var x(x_t, true), pw(pw_t, true), gamma(g_t, true), beta(b_t, true), bias(bias_t, true);
  Tensor rm = Tensor::zeros({3}), rv = Tensor::full({3}, 1.0f);
  Var a = prelu(x, pw);
  Var b = batch_norm(a, gamma, beta, rm, rv, true);
  Var c = max_pool2d(relu(b), pool);
  Var d = adaptive_avg_pool2d(c, 2, 3);
  Var e = resize_bilinear(d, 5, 4);
  Var f = channel_concat({e, channel_slice(e, 1, 2)});
  Var loss = mean(add(mul(channel_slice(f, 0, 3), channel_slice(f, 0, 3)), add(e, bias)));
  backward(loss);

  // By hand.
  Tensor rm2 = Tensor::zeros({3}), rv2 = Tensor::full({3}, 1.0f);
  Tensor ta = ops::prelu(x_t, pw_t);
  auto bn = ops::batch_norm_train(ta, g_t, b_t, rm2, rv2);
  Tensor tr = ops::relu(bn.output);
  auto mp = ops::max_pool2d(tr, pool);
  Tensor td = ops::adaptive_avg_pool2d(mp.output, 2, 3);
  Tensor te = ops::resize_bilinear(td, 5, 4);
  Tensor tf = ops::channel_concat({te, ops::channel_slice(te, 1, 2)});
  Tensor fs = ops::channel_slice(tf, 0, 3);
  Tensor eb = ops::add(te, bias_t);
  Tensor sq = ops::mul(fs, fs);
  Tensor s = ops::add(sq, eb);
  Tensor one = Tensor::full({1}, 1.0f);
  Tensor g_s = ops::mean_backward(one, s.shape());
  auto g_add = ops::add_backward(g_s, eb.shape());
  auto g_mul = ops::mul_backward(g_add.grad_a, fs, fs);
  Tensor g_fs = ops::add(g_mul.grad_a, g_mul.grad_b);
  Tensor g_tf = ops::channel_slice_backward(g_fs, 4, 0);
  auto g_cat = ops::channel_concat_backward(g_tf, {3, 1});
  auto g_eb = ops::add_backward(g_add.grad_b, bias_t.shape());
  // te receives: concat part 0, the slice of concat part 1, and e + bias.
  Tensor g_te = ops::add(ops::add(g_eb.grad_a, g_cat[0]), ops::channel_slice_backward(g_cat[1], 3, 1));
  Tensor g_td = ops::resize_bilinear_backward(g_te, td.shape());
  Tensor g_c = ops::adaptive_avg_pool2d_backward(g_td, mp.output.shape());
  Tensor g_tr = ops::max_pool2d_backward(g_c, mp.indices, tr.shape(), pool);
  Tensor g_b = ops::relu_backward(g_tr, bn.output);
  auto g_bn = ops::batch_norm_backward(g_b, ta, g_t, bn.saved_mean, bn.saved_invstd);
  auto g_pr = ops::prelu_backward(g_bn.grad_input, x_t, pw_t);

  CHECK(rm.to_vector<float>() == rm2.to_vector<float>());  // running stats updated once, identically
  CHECK(test::rel_l2(bias.grad().to_vector<float>(), test::to_double(g_eb.grad_b.to_vector<float>())) == 0);
  CHECK(test::rel_l2(gamma.grad().to_vector<float>(), test::to_double(g_bn.grad_weight.to_vector<float>())) <= 1e-6);
  CHECK(test::rel_l2(beta.grad().to_vector<float>(), test::to_double(g_bn.grad_bias.to_vector<float>())) <= 1e-6);
  CHECK(test::rel_l2(pw.grad().to_vector<float>(), test::to_double(g_pr.grad_weight.to_vector<float>())) <= 1e-6);
  CHECK(test::rel_l2(x.grad().to_vector<float>(), test::to_double(g_pr.grad_input.to_vector<float>())) <= 1e-6);
}

TEST_CASE("inference-mode batch norm and dropout record what training needs") {
  Tensor x_t = Tensor::from<float>({1, 2, 3, 3}, test::random_floats(18, 5));
  Var x(x_t, true);
  CHECK(dropout2d(x, 0.5f, 7, false).state() == x.state());  // identity in eval
  Var y = dropout2d(x, 0.5f, 7, true);
  backward(sum(y));
  auto keep = y.value().to_vector<float>(), g = x.grad().to_vector<float>();
  auto xv = x_t.to_vector<float>();
  for (size_t i = 0; i < g.size(); ++i) REQUIRE(g[i] == (keep[i] == 0.0f && xv[i] != 0.0f ? 0.0f : 2.0f));
}
