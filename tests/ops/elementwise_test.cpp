// Elementwise arithmetic, fills and sums against double references, including chunked
// (small-window) and unaligned-view paths.
#include <catch2/catch.hpp>

#include "heatnet/error.hpp"
#include "heatnet/ops/elementwise.hpp"
#include "heatnet/ops/reduce.hpp"
#include "support/op_check.hpp"
#include "small_chunks.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {

enum class Op { Add, Sub, Mul };
double apply(Op op, double a, double b) { return op == Op::Add ? a + b : op == Op::Sub ? a - b : a * b; }
Tensor run(Op op, const Tensor& a, const Tensor& b) {
  return op == Op::Add ? ops::add(a, b) : op == Op::Sub ? ops::sub(a, b) : ops::mul(a, b);
}

void check_binary(const Shape& shape, bool per_channel, uint32_t seed) {
  int64_t n = shape_numel(shape), c = shape[1], inner = n / (shape[0] * c);
  Shape bshape = per_channel ? Shape{c} : shape;
  auto a = random_floats(size_t(n), seed), b = random_floats(size_t(shape_numel(bshape)), seed + 1);
  Tensor ta = Tensor::from(shape, a), tb = Tensor::from(bshape, b);
  for (Op op : {Op::Add, Op::Sub, Op::Mul}) {
    std::vector<double> want(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) want[i] = apply(op, a[i], b[per_channel ? (i / inner) % c : i]);
    auto got = run(op, ta, tb).to_vector<float>();
    INFO("shape " << shape_string(shape) << " op " << int(op));
    CHECK(rel_l2(got, want) <= 1e-6);
  }
}

std::vector<double> channel_sums(const std::vector<float>& x, int64_t n, int64_t c, int64_t inner) {
  std::vector<double> s(size_t(c), 0.0);
  for (int64_t i = 0; i < n * c * inner; ++i) s[(i / inner) % c] += x[i];
  return s;
}

}  // namespace

TEST_CASE("add, sub and mul of same-shape tensors match the reference") {
  check_binary({3, 5, 7, 9}, false, 1);
  check_binary({1, 1, 1, 1}, false, 2);
  check_binary({2, 3, 17}, false, 3);
  check_binary({2, 4, 6, 8}, false, 10);  // whole vec4s: the VEC4 kernels
}

TEST_CASE("add, sub and mul broadcast a per-channel vector") {
  check_binary({2, 3, 5, 7}, true, 4);
  check_binary({1, 13, 1, 1}, true, 5);
  check_binary({4, 6, 3}, true, 6);
  check_binary({2, 3, 4, 5}, true, 16);  // inner 20: the VEC4 kernels
  // [1, C, 1, 1] is accepted as well as [C].
  auto a = random_floats(2 * 3 * 4, 7), b = random_floats(3, 8);
  auto x = ops::add(Tensor::from({2, 3, 4}, a), Tensor::from({1, 3, 1}, b)).to_vector<float>();
  for (int i = 0; i < 24; ++i) REQUIRE(x[i] == a[i] + b[(i / 4) % 3]);
}

TEST_CASE("binary ops reject mismatched shapes with a clear error") {
  Tensor a = Tensor::zeros({2, 3, 4, 4}), b = Tensor::zeros({4});
  CHECK_THROWS_AS(ops::add(a, b), Error);
  CHECK_THROWS_WITH(ops::mul(a, Tensor::zeros({2, 3, 4, 5})), Catch::Contains("shape"));
}

TEST_CASE("scale, add_scalar and fill are exact") {
  auto a = random_floats(1001, 9);
  Tensor t = Tensor::from({7, 11, 13}, a);
  auto s = ops::scale(t, -2.5f).to_vector<float>();
  auto p = ops::add_scalar(t, 0.75f).to_vector<float>();
  for (size_t i = 0; i < a.size(); ++i) {
    REQUIRE(s[i] == a[i] * -2.5f);
    REQUIRE(p[i] == a[i] + 0.75f);
  }
  Tensor f(Shape{3, 37});
  ops::fill(f, 3.25f);
  for (float v : f.to_vector<float>()) REQUIRE(v == 3.25f);
  for (float v : ops::full_like(t, -1.0f).to_vector<float>()) REQUIRE(v == -1.0f);
}

TEST_CASE("sum and mean of a whole tensor over one, two and three reduction passes") {
  for (int64_t n : {1, 4095, 4097, 100003, 16777216 + 4099}) {
    auto x = random_floats(size_t(n), uint32_t(n), -0.5f, 1.0f);
    double want = 0;
    for (float v : x) want += v;
    Tensor t = Tensor::from({n}, x);
    Tensor s = ops::sum(t), m = ops::mean(t);
    CHECK(s.numel() == 1);
    INFO("n = " << n);
    CHECK(rel_l2(s.to_vector<float>(), {want}) <= 1e-5);
    CHECK(rel_l2(m.to_vector<float>(), {want / double(n)}) <= 1e-5);
  }
}

TEST_CASE("sum and mean per channel") {
  // {3, 5, 257, 301}: 77,357 positions a plane, summed in 303 strands.
  for (Shape shape : {Shape{2, 3, 5, 7}, Shape{1, 1, 1, 1}, Shape{5, 4, 33, 31}, Shape{3, 2}, Shape{3, 5, 257, 301}}) {
    int64_t n = shape[0], c = shape[1], inner = shape_numel(shape) / (n * c);
    auto x = random_floats(size_t(shape_numel(shape)), uint32_t(c * 7 + n));
    auto want = channel_sums(x, n, c, inner);
    Tensor t = Tensor::from(shape, x);
    INFO("shape " << shape_string(shape));
    CHECK(rel_l2(ops::sum_per_channel(t).to_vector<float>(), want) <= 1e-5);
    for (auto& w : want) w /= double(n * inner);
    CHECK(rel_l2(ops::mean_per_channel(t).to_vector<float>(), want) <= 1e-5);
  }
}

TEST_CASE("chunked windows give the same results as whole-tensor bindings") {
  SmallChunks small(4096);
  Shape shape{5, 3, 17, 19};  // 4845 elements per 5 samples: 2 element chunks, 2 sample chunks
  int64_t n = shape_numel(shape);
  auto a = random_floats(size_t(n), 21), b = random_floats(size_t(n), 22), bc = random_floats(3, 23);
  Tensor ta = Tensor::from(shape, a), tb = Tensor::from(shape, b), tc = Tensor::from({3}, bc);
  auto sum_ab = ops::add(ta, tb).to_vector<float>();
  auto mul_c = ops::mul(ta, tc).to_vector<float>();
  for (int64_t i = 0; i < n; ++i) {
    REQUIRE(sum_ab[i] == a[i] + b[i]);
    REQUIRE(mul_c[i] == a[i] * bc[(i / (17 * 19)) % 3]);
  }
  double want = 0;
  for (float v : a) want += v;
  CHECK(rel_l2(ops::sum(ta).to_vector<float>(), {want}) <= 1e-5);
  CHECK(rel_l2(ops::sum_per_channel(ta).to_vector<float>(), channel_sums(a, 5, 3, 17 * 19)) <= 1e-5);
  Tensor t4 = Tensor::from({5, 3, 16, 19}, random_floats(5 * 3 * 16 * 19, 24));  // VEC4 chunks
  auto v4 = t4.to_vector<float>();
  auto sc = ops::scale(t4, 3.0f).to_vector<float>();
  for (size_t i = 0; i < v4.size(); ++i) REQUIRE(sc[i] == v4[i] * 3.0f);
}

TEST_CASE("ops read views that start at unaligned offsets") {
  auto a = random_floats(7 * 5, 31), b = random_floats(7 * 5, 32);
  Tensor ta = Tensor::from({7, 5}, a), tb = Tensor::from({7, 5}, b);
  // Rows 1..6 start 20 bytes in: not a multiple of the storage-offset alignment.
  auto x = ops::sub(ta.slice_rows(1, 5), tb.slice_rows(3, 7)).to_vector<float>();
  for (int i = 0; i < 20; ++i) REQUIRE(x[i] == a[5 + i] - b[15 + i]);
  // Rows of 8 floats: views 32 bytes apart keep the VEC4 kernels.
  auto c = random_floats(6 * 8, 33);
  Tensor tc = Tensor::from({6, 8}, c);
  auto y = ops::mul(tc.slice_rows(1, 3), tc.slice_rows(4, 6)).to_vector<float>();
  for (int i = 0; i < 16; ++i) REQUIRE(y[i] == c[8 + i] * c[32 + i]);
  auto s = ops::sum(ta.slice_rows(3, 4)).to_vector<float>();
  double want = 0;
  for (int i = 15; i < 20; ++i) want += a[i];
  CHECK(rel_l2(s, {want}) <= 1e-6);
}

TEST_CASE("elementwise ops and sums on a tensor larger than one binding may span") {
  // 9 * 2000 * 2000 floats = 144 MB, past lavapipe's 128 MiB maxStorageBufferRange.
  const int64_t c = 9, hw = 2000 * 2000, n = c * hw;
  std::vector<float> a(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) a[i] = float(i % 1001) * 0.001f - 0.25f;
  std::vector<float> bc{1, 2, 3, 4, 5, 6, 7, 8, 9};
  Tensor ta = Tensor::from({1, c, 2000, 2000}, a);
  auto got = ops::add(ta, Tensor::from({c}, bc)).to_vector<float>();
  long long bad = -1;
  for (int64_t i = 0; i < n && bad < 0; ++i)
    if (got[i] != a[i] + bc[i / hw]) bad = i;
  CHECK(bad == -1);
  double want = 0;
  for (float v : a) want += v;
  CHECK(rel_l2(ops::sum(ta).to_vector<float>(), {want}) <= 1e-5);
}

namespace {
// Reference a (op) b with b per-channel when `channels` > 0, as doubles.
std::vector<double> ref_binary(Op op, const std::vector<double>& a, const std::vector<double>& b, int64_t c,
                               int64_t inner) {
  std::vector<double> y(a.size());
  for (size_t i = 0; i < a.size(); ++i) y[i] = apply(op, a[i], b[c ? (i / inner) % c : i]);
  return y;
}
}  // namespace

TEST_CASE("gradients of add, sub and mul, same-shape and per-channel, against finite differences") {
  for (bool per_channel : {false, true}) {
    Shape shape{2, 3, 4, 5};
    const int64_t c = per_channel ? 3 : 0, inner = 20;
    Shape bshape = per_channel ? Shape{1, 3, 1, 1} : shape;
    auto a = random_floats(size_t(shape_numel(shape)), 81), b = random_floats(size_t(shape_numel(bshape)), 82);
    auto dy = random_floats(a.size(), 83, 0.1f, 1.0f);
    Tensor ta = Tensor::from(shape, a), tb = Tensor::from(bshape, b), tdy = Tensor::from(shape, dy);
    for (Op op : {Op::Add, Op::Sub, Op::Mul}) {
      ops::BinaryGrads g = op == Op::Add   ? ops::add_backward(tdy, bshape)
                           : op == Op::Sub ? ops::sub_backward(tdy, bshape)
                                           : ops::mul_backward(tdy, ta, tb);
      auto ad = to_double(a), bd = to_double(b), dyd = to_double(dy);
      auto fa = finite_difference_grad([&](const std::vector<double>& v) { return ref_binary(op, v, bd, c, inner); }, ad, dyd);
      auto fb = finite_difference_grad([&](const std::vector<double>& v) { return ref_binary(op, ad, v, c, inner); }, bd, dyd);
      INFO("per_channel " << per_channel << " op " << int(op));
      CHECK(g.grad_b.shape() == bshape);
      CHECK(rel_l2(g.grad_a.to_vector<float>(), fa) <= 1e-5);
      CHECK(rel_l2(g.grad_b.to_vector<float>(), fb) <= 1e-5);
    }
  }
}

TEST_CASE("gradients of sum and mean, whole and per channel") {
  Shape shape{3, 4, 5, 3};
  const int64_t n = shape_numel(shape);
  auto x = to_double(random_floats(size_t(n), 91));
  std::vector<double> one{0.75};
  auto sum_ref = [&](const std::vector<double>& v) {
    double s = 0;
    for (double e : v) s += e;
    return std::vector<double>{s};
  };
  auto fs = finite_difference_grad(sum_ref, x, one);
  Tensor g = Tensor::full({}, 0.75f);
  CHECK(rel_l2(ops::sum_backward(g, shape).to_vector<float>(), fs) <= 1e-6);
  for (auto& v : fs) v /= double(n);
  CHECK(rel_l2(ops::mean_backward(g, shape).to_vector<float>(), fs) <= 1e-6);
  CHECK(ops::sum_backward(g, shape).shape() == shape);

  std::vector<float> gc{1.0f, -2.0f, 0.5f, 3.0f};
  auto chan_ref = [&](const std::vector<double>& v) {
    std::vector<double> s(4, 0.0);
    for (size_t i = 0; i < v.size(); ++i) s[(i / 15) % 4] += v[i];
    return s;
  };
  auto fc = finite_difference_grad(chan_ref, x, to_double(gc));
  Tensor tg = Tensor::from({4}, gc);
  CHECK(rel_l2(ops::sum_per_channel_backward(tg, shape).to_vector<float>(), fc) <= 1e-6);
  for (auto& v : fc) v /= 45.0;
  CHECK(rel_l2(ops::mean_per_channel_backward(tg, shape).to_vector<float>(), fc) <= 1e-6);
}
