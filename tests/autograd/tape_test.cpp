// The autograd tape, exercised with small host-computed ops so that only the graph logic is
// under test: accumulation, order, no_grad, freezing, freeing, and repeat-backward errors.
#include <catch2/catch.hpp>

#include <memory>

#include "heatnet/autograd/var.hpp"
#include "heatnet/error.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "support/op_check.hpp"

using namespace heatnet;
using namespace heatnet::autograd;

namespace {

std::vector<float> host(const Tensor& t) { return t.to_vector<float>(); }
Tensor dev(const Shape& s, const std::vector<float>& v) { return Tensor::from<float>(s, v); }

Var mul(const Var& a, const Var& b, std::shared_ptr<int> sentinel = nullptr) {
  auto va = host(a.value()), vb = host(b.value());
  std::vector<float> out(va.size());
  for (size_t i = 0; i < va.size(); ++i) out[i] = va[i] * vb[i];
  Shape s = a.shape();
  return record(dev(s, out), {a, b},
                [va, vb, s, sentinel](const Tensor& g) {
                  auto vg = host(g);
                  std::vector<float> ga(vg.size()), gb(vg.size());
                  for (size_t i = 0; i < vg.size(); ++i) ga[i] = vg[i] * vb[i], gb[i] = vg[i] * va[i];
                  return std::vector<Tensor>{dev(s, ga), dev(s, gb)};
                },
                "mul");
}

Var scale(const Var& a, float c) {
  auto va = host(a.value());
  for (auto& v : va) v *= c;
  Shape s = a.shape();
  return record(dev(s, va), {a},
                [s, c](const Tensor& g) {
                  auto vg = host(g);
                  for (auto& v : vg) v *= c;
                  return std::vector<Tensor>{dev(s, vg)};
                },
                "scale");
}

Var plus(const Var& a, const Var& b) {
  return record(ops::add(a.value(), b.value()), {a, b},
                [](const Tensor& g) { return std::vector<Tensor>{g, g}; }, "plus");
}

Var sum(const Var& a) {
  float total = 0;
  for (float v : host(a.value())) total += v;
  Shape s = a.shape();
  int64_t n = a.value().numel();
  return record(dev({1}, {total}), {a},
                [s, n](const Tensor& g) {
                  float vg = host(g)[0];
                  return std::vector<Tensor>{dev(s, std::vector<float>(static_cast<size_t>(n), vg))};
                },
                "sum");
}

}  // namespace

TEST_CASE("a tensor used twice accumulates both gradients") {
  std::vector<float> x0{1, -2, 3.5f, 0.25f, 7};
  Var x(dev({5}, x0), true, "x");
  Var loss = sum(plus(mul(x, x), scale(x, 3)));  // sum(x^2 + 3x)
  backward(loss);
  auto g = host(x.grad());
  for (size_t i = 0; i < x0.size(); ++i) REQUIRE(g[i] == Approx(2 * x0[i] + 3));
}

TEST_CASE("gradients flow through a reused intermediate in tape order") {
  std::vector<float> x0{0.5f, -1, 2};
  Var x(dev({3}, x0), true);
  Var y = scale(x, 2);
  Var loss = sum(mul(y, y));  // sum(4x^2): 8x
  backward(loss);
  auto g = host(x.grad());
  for (size_t i = 0; i < 3; ++i) REQUIRE(g[i] == Approx(8 * x0[i]));
}

TEST_CASE("no_grad records nothing") {
  Var x(dev({3}, {1, 2, 3}), true);
  int64_t before = live_nodes();
  {
    NoGrad guard;
    CHECK_FALSE(grad_enabled());
    Var y = mul(x, x);
    CHECK_FALSE(y.requires_grad());
    CHECK(live_nodes() == before);
  }
  CHECK(grad_enabled());
  Var z = mul(x, x);
  CHECK(z.requires_grad());
  CHECK(live_nodes() == before + 1);
}

TEST_CASE("a frozen leaf gets no gradient, the others still do") {
  Var w(dev({2}, {3, 4}), true, "w"), x(dev({2}, {5, 6}), true, "x");
  w.set_requires_grad(false);
  backward(sum(mul(w, x)));
  CHECK_FALSE(w.grad().defined());
  auto gx = host(x.grad());
  CHECK(gx == std::vector<float>{3, 4});
}

TEST_CASE("saved activations are freed as soon as their node has run") {
  auto sentinel = std::make_shared<int>(1);
  std::weak_ptr<int> watch = sentinel;
  Var x(dev({2}, {1, 2}), true);
  int64_t before = live_nodes();
  Var loss = sum(mul(x, x, std::move(sentinel)));
  CHECK_FALSE(watch.expired());  // the closure holds it
  backward(loss);
  CHECK(watch.expired());        // freed by backward although `loss` is still alive
  REQUIRE_THROWS_WITH(backward(loss), Catch::Matchers::Contains("already run backward"));
  loss = Var();
  CHECK(live_nodes() == before);
}

TEST_CASE("a forward that is dropped frees its graph") {
  Var x(dev({4}, {1, 2, 3, 4}), true);
  int64_t before = live_nodes();
  {
    Var y = sum(plus(mul(x, x), scale(x, 2)));
    CHECK(live_nodes() == before + 4);
  }
  CHECK(live_nodes() == before);
}

TEST_CASE("leaf gradients accumulate across backward calls until zeroed") {
  Var x(dev({2}, {1, -1}), true);
  backward(sum(scale(x, 5)));
  backward(sum(scale(x, 5)));
  CHECK(host(x.grad()) == std::vector<float>{10, 10});
  x.zero_grad();
  CHECK_FALSE(x.grad().defined());
  backward(sum(scale(x, 5)), Tensor::full({1}, 2.0f));  // an explicit seed
  CHECK(host(x.grad()) == std::vector<float>{10, 10});
}
