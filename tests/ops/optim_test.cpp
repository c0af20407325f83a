// Optimiser updates over several steps against double references of torch.optim's rules.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "heatnet/ops/optim.hpp"
#include "support/op_check.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
constexpr int64_t kN = 1031;
constexpr int kSteps = 5;
using Vec = std::vector<double>;

std::vector<float> grad_at(int step) { return random_floats(size_t(kN), 500 + uint32_t(step), -1, 1); }

// Runs `step` kSteps times on the GPU and `ref` on doubles, then compares the parameters.
template <class GpuStep, class RefStep>
void check_steps(GpuStep gpu_step, RefStep ref_step) {
  auto p0 = random_floats(size_t(kN), 77, -1, 1);
  Tensor p = Tensor::from<float>({kN}, p0);
  Vec pr = to_double(p0);
  for (int s = 0; s < kSteps; ++s) {
    auto g = grad_at(s);
    gpu_step(p, Tensor::from<float>({kN}, g));
    ref_step(pr, to_double(g), s);
  }
  CHECK(rel_l2(p.to_vector<float>(), pr) <= 1e-5);
  Vec moved(pr.size());
  for (size_t i = 0; i < pr.size(); ++i) moved[i] = pr[i] - p0[i];
  auto got = p.to_vector<float>();
  std::vector<float> got_moved(got.size());
  for (size_t i = 0; i < got.size(); ++i) got_moved[i] = got[i] - p0[i];
  CHECK(rel_l2(got_moved, moved) <= 1e-5);  // the update itself, not only the sum
}
}  // namespace

TEST_CASE("sgd_step: plain, momentum, dampening, nesterov, weight decay") {
  struct Case { float lr, mu, damp, wd; bool nesterov; };
  for (Case c : {Case{0.1f, 0, 0, 0, false}, Case{0.05f, 0.9f, 0, 1e-2f, false}, Case{0.05f, 0.9f, 0.3f, 0, false},
                 Case{0.02f, 0.8f, 0, 5e-4f, true}}) {
    INFO("lr " << c.lr << " momentum " << c.mu << " dampening " << c.damp << " nesterov " << c.nesterov);
    ops::SgdOptions o{c.lr, c.mu, c.damp, c.wd, c.nesterov};
    ops::SgdState st;
    Vec buf;
    check_steps([&](Tensor& p, const Tensor& g) { ops::sgd_step(p, g, st, o); },
                [&](Vec& p, const Vec& g, int step) {
                  if (step == 0) buf.assign(p.size(), 0.0);
                  for (size_t i = 0; i < p.size(); ++i) {
                    double d = g[i] + c.wd * p[i];
                    if (c.mu != 0) {
                      buf[i] = step == 0 ? d : c.mu * buf[i] + (1 - c.damp) * d;
                      d = c.nesterov ? d + c.mu * buf[i] : buf[i];
                    }
                    p[i] -= c.lr * d;
                  }
                });
  }
}

TEST_CASE("rmsprop_step: defaults, centered, momentum, weight decay") {
  struct Case { float wd, mu; bool centered; };
  for (Case c : {Case{0, 0, false}, Case{1e-2f, 0, true}, Case{0, 0.9f, false}, Case{1e-3f, 0.5f, true}}) {
    INFO("wd " << c.wd << " momentum " << c.mu << " centered " << c.centered);
    ops::RmspropOptions o;
    o.lr = 1e-3f;
    o.weight_decay = c.wd;
    o.momentum = c.mu;
    o.centered = c.centered;
    ops::RmspropState st;
    Vec v(size_t(kN), 0.0), m(size_t(kN), 0.0), b(size_t(kN), 0.0);
    const double alpha = 0.99, eps = 1e-8;
    check_steps([&](Tensor& p, const Tensor& g) { ops::rmsprop_step(p, g, st, o); },
                [&](Vec& p, const Vec& g, int) {
                  for (size_t i = 0; i < p.size(); ++i) {
                    double d = g[i] + c.wd * p[i];
                    v[i] = alpha * v[i] + (1 - alpha) * d * d;
                    double avg;
                    if (c.centered) {
                      m[i] = alpha * m[i] + (1 - alpha) * d;
                      avg = std::sqrt(v[i] - m[i] * m[i]) + eps;
                    } else {
                      avg = std::sqrt(v[i]) + eps;
                    }
                    if (c.mu > 0) {
                      b[i] = c.mu * b[i] + d / avg;
                      p[i] -= double(o.lr) * b[i];
                    } else {
                      p[i] -= double(o.lr) * d / avg;
                    }
                  }
                });
  }
}

TEST_CASE("adam_step: Adam and AdamW, with and without amsgrad") {
  for (bool decoupled : {false, true})
    for (bool ams : {false, true}) {
      INFO("adamw " << decoupled << " amsgrad " << ams);
      ops::AdamOptions o = decoupled ? ops::AdamOptions::adamw() : ops::AdamOptions{};
      if (!decoupled) o.weight_decay = 1e-3f;
      o.amsgrad = ams;
      o.lr = 1e-2f;
      o.beta2 = 0.99f;
      ops::AdamState st;
      Vec m(size_t(kN), 0.0), v(size_t(kN), 0.0), vmax(size_t(kN), 0.0);
      const double b1 = o.beta1, b2 = o.beta2, eps = o.eps, lr = o.lr, wd = o.weight_decay;
      check_steps([&](Tensor& p, const Tensor& g) { ops::adam_step(p, g, st, o); },
                  [&](Vec& p, const Vec& g, int step) {
                    double t = step + 1;
                    for (size_t i = 0; i < p.size(); ++i) {
                      double d = g[i];
                      if (decoupled) p[i] *= 1 - lr * wd;
                      else d += wd * p[i];
                      m[i] = b1 * m[i] + (1 - b1) * d;
                      v[i] = b2 * v[i] + (1 - b2) * d * d;
                      vmax[i] = std::max(vmax[i], v[i]);
                      double denom = std::sqrt(ams ? vmax[i] : v[i]) / std::sqrt(1 - std::pow(b2, t)) + eps;
                      p[i] -= lr / (1 - std::pow(b1, t)) * m[i] / denom;
                    }
                  });
      CHECK(st.step == kSteps);
    }
}

TEST_CASE("optimisers refuse a gradient of another size") {
  ops::AdamState st;
  REQUIRE_THROWS_WITH(ops::adam_step(Tensor::zeros({4}), Tensor::zeros({5}), st, {}), Catch::Matchers::Contains("differ in size"));
  ops::SgdState s;
  ops::SgdOptions o;
  o.nesterov = true;
  REQUIRE_THROWS_WITH(ops::sgd_step(Tensor::zeros({4}), Tensor::zeros({4}), s, o), Catch::Matchers::Contains("nesterov"));
}

TEST_CASE("an optimiser step over a buffer larger than one binding covers every element") {
  const int64_t n = (int64_t(1) << 25) + 777;
  Tensor p = Tensor::full({n}, 1.0f), g = Tensor::full({n}, 0.5f);
  ops::SgdState st;
  ops::sgd_step(p, g, st, ops::SgdOptions{0.1f, 0.9f, 0, 0, false});
  auto got = p.to_vector<float>();
  size_t bad = 0;
  for (float v : got) bad += v != 1.0f - 0.1f * 0.5f;
  CHECK(bad == 0);
}
