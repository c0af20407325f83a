// conv2d: every path's forward and gradients against the double-precision CPU reference,
// the reference backward against finite differences, and run-to-run determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/ops/conv2d.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/reference_conv.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using heatnet::ops::ConvPath;
using heatnet::test::ConvShape;

namespace {

// Odd sizes, K and C not multiples of 4, C = 1, strides, padding, dilation, 1x1 to 7x7.
const std::vector<ConvShape> kShapes = {
    {1, 3, 7, 9, 5, 3, 3, 1, 1, 1, 1, 1, 1},
    {2, 5, 11, 6, 7, 3, 3, 2, 2, 1, 1, 1, 1},
    {1, 1, 9, 10, 4, 3, 3, 1, 1, 2, 2, 2, 2},
    {2, 6, 8, 8, 9, 1, 1, 1, 1, 0, 0, 1, 1},
    {1, 2, 15, 13, 3, 7, 7, 2, 2, 3, 3, 1, 1},
    {1, 4, 6, 7, 8, 2, 3, 1, 2, 0, 1, 2, 1},
    {2, 8, 16, 20, 12, 3, 3, 1, 1, 1, 1, 1, 1},  // enough rows for several grad-weight splits
    {1, 3, 10, 12, 6, 5, 5, 1, 1, 2, 2, 1, 1},   // vec4 reads at every misalignment
    {1, 4, 16, 16, 5, 3, 3, 2, 2, 1, 1, 1, 1},   // strided grad-input by phases, vec4 reads
    // Shifted-pack kernels: two 32-channel output tiles with a ragged last one, an odd count
    // of column vec4s (the second of a lane's pair clamped), 16-channel grad-weight tiles.
    {1, 37, 9, 11, 36, 3, 3, 1, 1, 1, 1, 1, 1},
    {2, 7, 12, 12, 33, 3, 3, 1, 1, 2, 2, 2, 2},  // dilated, Q % 4 == 0: grad-weight by vec4s
    // 1x1 weights packed by vec4s (channels % 4 == 0): unaligned rows (a pack), aligned rows
    // (none) with a ragged second 32-channel block.
    {2, 8, 6, 9, 12, 1, 1, 1, 1, 0, 0, 1, 1},
    {1, 12, 4, 8, 40, 1, 1, 1, 1, 0, 0, 1, 1},
};

ops::Conv2dParams params_of(const ConvShape& s) { return {s.sh, s.sw, s.ph, s.pw, s.dh, s.dw}; }
Shape x_shape(const ConvShape& s) { return {s.N, s.C, s.H, s.W}; }
Shape w_shape(const ConvShape& s) { return {s.K, s.C, s.R, s.S}; }
Shape y_shape(const ConvShape& s) { return {s.N, s.K, s.P(), s.Q()}; }

std::string describe(const ConvShape& s) {
  return std::to_string(s.N) + "x" + std::to_string(s.C) + "x" + std::to_string(s.H) + "x" + std::to_string(s.W) +
         " K=" + std::to_string(s.K) + " " + std::to_string(s.R) + "x" + std::to_string(s.S) + " stride " +
         std::to_string(s.sh) + "," + std::to_string(s.sw) + " pad " + std::to_string(s.ph) + "," +
         std::to_string(s.pw) + " dilation " + std::to_string(s.dh) + "," + std::to_string(s.dw);
}

struct Data {
  std::vector<float> x, w, b, dy;
};
Data conv_data(const ConvShape& s, uint32_t seed) {
  return {test::random_floats(s.x_size(), seed), test::random_floats(s.w_size(), seed + 1),
          test::random_floats(size_t(s.K), seed + 2), test::random_floats(s.y_size(), seed + 3)};
}

void check_path(ConvPath path) {
  uint32_t seed = 100;
  for (const ConvShape& s : kShapes) {
    INFO(ops::conv_path_name(path) << " " << describe(s));
    Data d = conv_data(s, seed += 10);
    auto xd = test::to_double(d.x), wd = test::to_double(d.w), bd = test::to_double(d.b), dyd = test::to_double(d.dy);
    Tensor x = Tensor::from(x_shape(s), d.x), w = Tensor::from(w_shape(s), d.w), b = Tensor::from({s.K}, d.b);
    Tensor dy = Tensor::from(y_shape(s), d.dy);

    Tensor y = ops::conv2d(x, w, &b, params_of(s), path);
    Tensor y_nobias = ops::conv2d(x, w, nullptr, params_of(s), path);
    auto g = ops::conv2d_backward(dy, x, w, true, true, true, params_of(s), path);
    REQUIRE(y.shape() == y_shape(s));
    CHECK(test::rel_l2(y.to_vector<float>(), test::ref_conv_forward(s, xd, wd, &bd)) <= 1e-5);
    CHECK(test::rel_l2(y_nobias.to_vector<float>(), test::ref_conv_forward(s, xd, wd, nullptr)) <= 1e-5);
    CHECK(test::rel_l2(g.grad_input.to_vector<float>(), test::ref_conv_grad_input(s, dyd, wd)) <= 1e-5);
    CHECK(test::rel_l2(g.grad_weight.to_vector<float>(), test::ref_conv_grad_weight(s, dyd, xd)) <= 1e-5);
    CHECK(test::rel_l2(g.grad_bias.to_vector<float>(), test::ref_conv_grad_bias(s, dyd)) <= 1e-5);
  }
}

// Two runs of grad-weight and grad-bias give the same bits (fixed-order reductions).
void check_deterministic(ConvPath path, const ConvShape& s) {
  Data d = conv_data(s, 7);
  Tensor x = Tensor::from(x_shape(s), d.x), w = Tensor::from(w_shape(s), d.w), dy = Tensor::from(y_shape(s), d.dy);
  auto a = ops::conv2d_backward(dy, x, w, false, true, true, params_of(s), path);
  auto b = ops::conv2d_backward(dy, x, w, false, true, true, params_of(s), path);
  CHECK_FALSE(a.grad_input.defined());
  CHECK(test::first_mismatch(a.grad_weight.to_vector<float>(), b.grad_weight.to_vector<float>()) == -1);
  CHECK(test::first_mismatch(a.grad_bias.to_vector<float>(), b.grad_bias.to_vector<float>()) == -1);
}

}  // namespace

TEST_CASE("conv2d output size follows PyTorch") {
  CHECK(ops::conv2d_out_size(7, 3, 1, 1, 1) == 7);
  CHECK(ops::conv2d_out_size(11, 3, 2, 1, 1) == 6);
  CHECK(ops::conv2d_out_size(256, 7, 2, 3, 1) == 128);
  CHECK(ops::conv2d_out_size(9, 3, 1, 2, 2) == 9);
  CHECK(ops::conv2d_out_size(3, 3, 1, 0, 1) == 1);
  CHECK_THROWS_AS(ops::conv2d_out_size(2, 3, 1, 0, 1), InputError);
  CHECK(ops::conv2d_flops({1, 64, 64, 128}, {64, 64, 3, 3}, {1, 1, 1, 1, 1, 1}) == 2.0 * 64 * 64 * 128 * 64 * 9);
}

TEST_CASE("conv2d rejects bad arguments") {
  Tensor x = Tensor::zeros({1, 3, 8, 8}), w = Tensor::zeros({4, 2, 3, 3}), w3 = Tensor::zeros({4, 3, 3, 3});
  CHECK_THROWS_AS(ops::conv2d(x, w, nullptr, {}), InputError);
  Tensor bad_bias = Tensor::zeros({5});
  CHECK_THROWS_AS(ops::conv2d(x, w3, &bad_bias, {}), InputError);
  CHECK_THROWS_AS(ops::conv2d(x, w3, nullptr, {0, 1, 0, 0, 1, 1}), InputError);
  Tensor dy = Tensor::zeros({1, 4, 5, 5});
  CHECK_THROWS_AS(ops::conv2d_backward(dy, x, w3, true, true, true, {}), InputError);
}

TEST_CASE("conv2d reference backward matches finite differences of the reference forward") {
  for (const ConvShape& s : {kShapes[1], kShapes[5]}) {
    INFO(describe(s));
    Data d = conv_data(s, 3);
    auto xd = test::to_double(d.x), wd = test::to_double(d.w), bd = test::to_double(d.b), dyd = test::to_double(d.dy);
    auto fd_x = test::finite_difference_grad([&](const std::vector<double>& v) { return test::ref_conv_forward(s, v, wd, &bd); }, xd, dyd);
    auto fd_w = test::finite_difference_grad([&](const std::vector<double>& v) { return test::ref_conv_forward(s, xd, v, &bd); }, wd, dyd);
    auto fd_b = test::finite_difference_grad([&](const std::vector<double>& v) { return test::ref_conv_forward(s, xd, wd, &v); }, bd, dyd);
    CHECK(test::rel_l2(test::ref_conv_grad_input(s, dyd, wd), fd_x) <= 1e-7);
    CHECK(test::rel_l2(test::ref_conv_grad_weight(s, dyd, xd), fd_w) <= 1e-7);
    CHECK(test::rel_l2(test::ref_conv_grad_bias(s, dyd), fd_b) <= 1e-7);
  }
}

TEST_CASE("conv2d reference path matches the CPU reference") { check_path(ConvPath::Reference); }
TEST_CASE("conv2d cpu-device path matches the CPU reference") { check_path(ConvPath::CpuDevice); }
TEST_CASE("conv2d gpu path matches the CPU reference") { check_path(ConvPath::Gpu); }
// The shifted-pack kernels before their loops were flattened stay the before/after kernels.
TEST_CASE("conv2d cpu-device legacy shifted-pack kernels match the CPU reference") {
  setenv("HEATNET_CONV_TAPS_LEGACY", "1", 1);
  check_path(ConvPath::CpuDevice);
  unsetenv("HEATNET_CONV_TAPS_LEGACY");
}
// The flat loops make the same adds in the same order as the nested ones: the same bits.
TEST_CASE("conv2d cpu-device flat-loop kernels give the legacy kernels' bits") {
  // The forward's flat (c, r, s) reduction (C % 4 != 0) adds in another order: off here.
  setenv("HEATNET_CONV_FLATK_LEGACY", "1", 1);
  uint32_t seed = 500;
  for (const ConvShape& s : kShapes) {
    INFO(describe(s));
    Data d = conv_data(s, seed += 10);
    Tensor x = Tensor::from(x_shape(s), d.x), w = Tensor::from(w_shape(s), d.w), b = Tensor::from({s.K}, d.b);
    Tensor dy = Tensor::from(y_shape(s), d.dy);
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_TAPS_LEGACY", [&] {
      return ops::conv2d(x, w, &b, params_of(s), ConvPath::CpuDevice).to_vector<float>();
    }));
    CHECK(test::same_bits_as_legacy("HEATNET_CONV_TAPS_LEGACY", [&] {
      return ops::conv2d_backward(dy, x, w, true, false, false, params_of(s), ConvPath::CpuDevice).grad_input.to_vector<float>();
    }));
    // grad-weight with an even count of column vec4s takes cpu_wgrad_d, whose adds differ.
    if (s.Q() % 4 != 0 || (s.Q() / 4) % 2 == 1)
      CHECK(test::same_bits_as_legacy("HEATNET_CONV_TAPS_LEGACY", [&] {
        return ops::conv2d_backward(dy, x, w, false, true, false, params_of(s), ConvPath::CpuDevice).grad_weight.to_vector<float>();
      }));
  }
  unsetenv("HEATNET_CONV_FLATK_LEGACY");
}
// The fifth round's before kernels (channel-padded forward, float stores, scalar packs,
// packed 1x1 weights, grad-weight by workgroup blocks) stay tested as its oracle.
TEST_CASE("conv2d cpu-device fourth-round kernels match the CPU reference") {
  setenv("HEATNET_CONV_ROUND5_LEGACY", "1", 1);
  check_path(ConvPath::CpuDevice);
  unsetenv("HEATNET_CONV_ROUND5_LEGACY");
}
TEST_CASE("conv2d auto path matches the CPU reference") {
  ConvPath chosen = ops::resolve_conv_path(ConvPath::Auto, gpu::Device::global());
  CHECK(chosen == (gpu::Device::global().profile().is_cpu ? ConvPath::CpuDevice : ConvPath::Gpu));
  ConvShape s = kShapes[0];
  Data d = conv_data(s, 1);
  Tensor x = Tensor::from(x_shape(s), d.x), w = Tensor::from(w_shape(s), d.w);
  Tensor y = ops::conv2d(x, w, nullptr, params_of(s));
  CHECK(test::rel_l2(y.to_vector<float>(), test::ref_conv_forward(s, test::to_double(d.x), test::to_double(d.w), nullptr)) <= 1e-5);
}

TEST_CASE("conv2d grad-weight and grad-bias are bit-identical run to run") {
  for (ConvPath path : {ConvPath::Reference, ConvPath::CpuDevice, ConvPath::Gpu}) {
    INFO(ops::conv_path_name(path));
    check_deterministic(path, {2, 8, 16, 20, 12, 3, 3, 1, 1, 1, 1, 1, 1});
    check_deterministic(path, {2, 8, 16, 16, 12, 3, 3, 1, 1, 1, 1, 1, 1});  // cpu_wgrad_d: Q4v even
  }
}

// Inputs that start mid-buffer (a batch slice) bind at an aligned offset before their data.
TEST_CASE("conv2d reads tensors that start inside their buffer") {
  ConvShape s{2, 3, 7, 9, 5, 3, 3, 1, 1, 1, 1, 1, 1};
  ConvShape whole = s;
  whole.N = 3;
  Data d = conv_data(whole, 11);
  Tensor xs = Tensor::from(x_shape(whole), d.x).slice_rows(1, 3);
  Tensor dys = Tensor::from(y_shape(whole), d.dy).slice_rows(1, 3);
  Tensor w = Tensor::from(w_shape(s), d.w);
  std::vector<double> xd(d.x.begin() + long(s.C * s.H * s.W), d.x.end());
  std::vector<double> dyd(d.dy.begin() + long(s.y_size() / 2), d.dy.end());
  auto wd = test::to_double(d.w);
  for (ConvPath path : {ConvPath::Reference, ConvPath::CpuDevice, ConvPath::Gpu}) {
    INFO(ops::conv_path_name(path));
    Tensor y = ops::conv2d(xs, w, nullptr, params_of(s), path);
    auto g = ops::conv2d_backward(dys, xs, w, true, true, true, params_of(s), path);
    CHECK(test::rel_l2(y.to_vector<float>(), test::ref_conv_forward(s, xd, wd, nullptr)) <= 1e-5);
    CHECK(test::rel_l2(g.grad_input.to_vector<float>(), test::ref_conv_grad_input(s, dyd, wd)) <= 1e-5);
    CHECK(test::rel_l2(g.grad_weight.to_vector<float>(), test::ref_conv_grad_weight(s, dyd, xd)) <= 1e-5);
    CHECK(test::rel_l2(g.grad_bias.to_vector<float>(), test::ref_conv_grad_bias(s, dyd)) <= 1e-5);
  }
}

// When the split-K partials of every batch chunk would not fit one binding together (heatnet-r50's
// PSP bottleneck at batch 8: 10240 -> 1024 weights, one image a chunk), they are summed in
// groups of chunks, each group added to the last. Bindings lowered to 8192 floats here: one
// image a chunk, two chunks a group.
TEST_CASE("conv2d grad-weight sums the partials of many batch chunks in groups") {
  test::SmallChunks small(8192);
  ConvShape s{6, 8, 12, 12, 32, 3, 3, 1, 1, 1, 1, 1, 1};
  Data d = conv_data(s, 77);
  auto xd = test::to_double(d.x), dyd = test::to_double(d.dy);
  Tensor x = Tensor::from(x_shape(s), d.x), w = Tensor::from(w_shape(s), d.w), dy = Tensor::from(y_shape(s), d.dy);
  for (ConvPath path : {ConvPath::CpuDevice, ConvPath::Gpu}) {
    INFO(ops::conv_path_name(path));
    auto g = ops::conv2d_backward(dy, x, w, false, true, true, params_of(s), path);
    CHECK(test::rel_l2(g.grad_weight.to_vector<float>(), test::ref_conv_grad_weight(s, dyd, xd)) <= 1e-5);
    CHECK(test::rel_l2(g.grad_bias.to_vector<float>(), test::ref_conv_grad_bias(s, dyd)) <= 1e-5);
  }
}

// Tensors larger than one binding (128 MiB on lavapipe) run in batch chunks, and
// reductions over 34M positions need many splits (llvmpipe stops any invocation's loops
// after 65535 iterations). A 1x1 single-channel convolution keeps the expected values
// cheap: y = w x + b, dx = w dy, dw = sum(dy x), db = sum(dy).
TEST_CASE("conv2d splits tensors larger than one binding by batch") {
  const int64_t N = 3, H = 2400, W = 4800, img = H * W;
  const auto& prof = gpu::Device::global().profile();
  REQUIRE(uint64_t(N * img * 4) > std::min<uint64_t>(prof.max_storage_range, prof.max_texel_elements * 4));
  std::vector<float> xv = test::random_floats(size_t(N * img), 5), dyv = test::random_floats(size_t(N * img), 6);
  Tensor x = Tensor::from({N, 1, H, W}, xv), dy = Tensor::from({N, 1, H, W}, dyv);
  Tensor w = Tensor::from({1, 1, 1, 1}, std::vector<float>{0.75f}), b = Tensor::from({1}, std::vector<float>{0.25f});
  double dw = 0, db = 0;
  for (size_t i = 0; i < xv.size(); ++i) dw += double(dyv[i]) * xv[i], db += dyv[i];
  auto max_err = [](const std::vector<float>& got, const std::vector<float>& in, double scale, double add) {
    double e = 0;
    for (size_t i = 0; i < got.size(); ++i) e = std::max(e, std::abs(double(got[i]) - (scale * in[i] + add)));
    return e;
  };
  // The Gpu path's 64x64 tiles do 64x (4096x for grad-weight) the work of this 1x1
  // single-channel problem: minutes on a CPU device, so it runs here only on a real GPU.
  std::vector<ConvPath> paths = {ConvPath::Reference, ConvPath::CpuDevice};
  if (!prof.is_cpu) paths.push_back(ConvPath::Gpu);
  for (ConvPath path : paths) {
    INFO(ops::conv_path_name(path));
    Tensor y = ops::conv2d(x, w, &b, {}, path);
    CHECK(max_err(y.to_vector<float>(), xv, 0.75, 0.25) <= 1e-6);
    auto g = ops::conv2d_backward(dy, x, w, true, true, true, {}, path);
    CHECK(max_err(g.grad_input.to_vector<float>(), dyv, 0.75, 0.0) <= 1e-6);
    CHECK(std::abs(g.grad_weight.to_vector<float>()[0] - dw) <= 1e-5 * std::max(1.0, std::abs(dw)) + 0.05);
    CHECK(std::abs(g.grad_bias.to_vector<float>()[0] - db) <= 1e-5 * std::max(1.0, std::abs(db)) + 0.05);
  }
}
