// grid_sample's texel-run forward (forward_runs.comp) and grid gradient (backward_grid_runs.comp)
// and its local input gradient (gather_local.comp) against the kernels they replace (HEATNET_GRID_SAMPLE_LEGACY=1: the same
// sums in the same order, so the same bits) and the double-precision reference.
#include <catch2/catch.hpp>

#include <cmath>

#include "heatnet/ops/grid_sample.hpp"
#include "support/op_check.hpp"
#include "support/reference_losses.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
// A same-size warp: pixel (x, y) samples (x, y) rotated by `angle` about the centre, scaled by
// `scale` and moved by (sx, sy) pixels, plus `jitter` pixels of noise (align_corners false).
std::vector<float> warp_grid(int64_t N, int64_t H, int64_t W, float sx, float sy, float angle, float scale,
                             float jitter, uint32_t seed) {
  std::vector<float> g(size_t(N * H * W * 2));
  auto noise = random_floats(g.size(), seed, -1.0f, 1.0f);
  for (int64_t n = 0; n < N; ++n)
    for (int64_t y = 0; y < H; ++y)
      for (int64_t x = 0; x < W; ++x) {
        const float cx = float(x) - 0.5f * float(W - 1), cy = float(y) - 0.5f * float(H - 1);
        const float rx = scale * (std::cos(angle) * cx - std::sin(angle) * cy) + 0.5f * float(W - 1) + sx;
        const float ry = scale * (std::sin(angle) * cx + std::cos(angle) * cy) + 0.5f * float(H - 1) + sy;
        const size_t i = size_t(((n * H + y) * W + x) * 2);
        g[i] = (2.0f * (rx + jitter * noise[i]) + 1.0f) / float(W) - 1.0f;
        g[i + 1] = (2.0f * (ry + jitter * noise[i + 1]) + 1.0f) / float(H) - 1.0f;
      }
  return g;
}

// The grid gradient jumps where a sample's source coordinate is an integer (the bilinear
// corners change), and float and double round such samples to either side: the reference check
// leaves out the grid points within 1e-3 pixels of one (the bit check against the oracle covers all).
void drop_kinks(std::vector<float>& got, ref::Vec& want, const std::vector<float>& gv, int64_t H, int64_t W, bool align) {
  for (size_t i = 0; i < gv.size(); ++i) {
    const double size = double(i % 2 == 0 ? W : H), g = gv[i];
    const double at = align ? (g + 1.0) / 2.0 * (size - 1.0) : ((g + 1.0) * size - 1.0) / 2.0;
    if (std::abs(at - std::round(at)) < 1e-3) got[i - i % 2] = got[i - i % 2 + 1] = 0.0f, want[i - i % 2] = want[i - i % 2 + 1] = 0.0;
  }
}

struct Warp {
  const char* name;
  float sx, sy, angle, scale, jitter;
  bool local;  // whether the local gather takes it
};

void check_grid(int64_t N, int64_t C, int64_t H, int64_t W, const std::vector<float>& gv, bool want_local,
                bool align = false) {
  INFO("align_corners " << align);
  ref::GridShape s{size_t(N), size_t(C), size_t(H), size_t(W), size_t(H), size_t(W), align};
  auto iv = random_floats(size_t(N * C * H * W), 71), ov = random_floats(size_t(N * C * H * W), 72);
  Tensor in = Tensor::from<float>({N, C, H, W}, iv), go = Tensor::from<float>({N, C, H, W}, ov);
  Tensor grid = Tensor::from<float>({N, H, W, 2}, gv);
  const Shape in_shape{N, C, H, W};
  auto out = ops::grid_sample(in, grid, align).to_vector<float>();
  CHECK(rel_l2(out, ref::grid_sample(to_double(iv), to_double(gv), s)) <= 1e-5);
  CHECK(same_bits_as_legacy("HEATNET_GRID_SAMPLE_LEGACY", [&] { return ops::grid_sample(in, grid, align).to_vector<float>(); }));
  ref::Vec gin, ggrid;
  ref::grid_sample_backward(to_double(ov), to_double(iv), to_double(gv), s, gin, ggrid);
  auto got = ops::grid_sample_backward_input(go, grid, in_shape, align).to_vector<float>();
  CHECK(ops::detail::grid_sample_last_input_was_local() == want_local);
  CHECK(rel_l2(got, gin) <= 1e-5);
  CHECK(first_mismatch(ops::grid_sample_backward_input(go, grid, in_shape, align).to_vector<float>(), got) == -1);
  CHECK(same_bits_as_legacy("HEATNET_GRID_SAMPLE_LEGACY",
                            [&] { return ops::grid_sample_backward_input(go, grid, in_shape, align).to_vector<float>(); }));
  auto gg = ops::grid_sample_backward_grid(go, in, grid, align).to_vector<float>();
  CHECK(first_mismatch(ops::grid_sample_backward_grid(go, in, grid, align).to_vector<float>(), gg) == -1);
  CHECK(ops::detail::grid_sample_last_grid_was_runs() == (W % 8 == 0));  // the texel runs take W % 8 == 0
  drop_kinks(gg, ggrid, gv, H, W, align);
  CHECK(rel_l2(gg, ggrid) <= 1e-5);
  CHECK(same_bits_as_legacy("HEATNET_GRID_SAMPLE_LEGACY",
                            [&] { return ops::grid_sample_backward_grid(go, in, grid, align).to_vector<float>(); }));
}
}  // namespace

TEST_CASE("grid_sample local paths match the sorted gather and the reference on same-size warps") {
  // the bench's kind of shift, shifts that leave the image, a small rotation and zoom (windows
  // of several displacements), jitter, and a far warp that the local gather must refuse
  for (Warp w : {Warp{"shift", 2.56f, -1.28f, 0.0f, 1.0f, 0.0f, true}, Warp{"shift left up", -3.3f, -2.7f, 0.0f, 1.0f, 0.0f, true},
                 Warp{"integer shift", 1.0f, 2.0f, 0.0f, 1.0f, 0.0f, true},
                 Warp{"rotate and zoom", 0.4f, 0.7f, 0.03f, 0.97f, 0.0f, true},
                 Warp{"jitter", 0.3f, -0.2f, 0.0f, 1.0f, 0.9f, true}, Warp{"far shift", 40.0f, 3.0f, 0.0f, 1.0f, 0.0f, false},
                 Warp{"half scale", 0.0f, 0.0f, 0.0f, 0.5f, 0.0f, false}}) {
    INFO(w.name);
    for (bool align : {false, true})  // align_corners moves samples by under half a pixel: as local
      check_grid(2, 3, 37, 48, warp_grid(2, 37, 48, w.sx, w.sy, w.angle, w.scale, w.jitter, 81), w.local, align);
  }
}

TEST_CASE("grid_sample local input gradient falls back for random grids and keeps every channel") {
  SECTION("random grid: the sorted gather (and every grid gradient run listed for the rest kernel)") {
    for (bool align : {false, true}) check_grid(1, 2, 16, 24, random_floats(16 * 24 * 2, 91, -1.1f, 1.1f), false, align);
  }
  SECTION("a larger random grid: rest invocations take several listed runs each") {
    check_grid(1, 2, 64, 128, random_floats(64 * 128 * 2, 94, -1.2f, 1.2f), false);
  }
  SECTION("widths that are not whole runs take the old kernels") {
    for (bool align : {false, true}) {
      check_grid(1, 3, 13, 30, warp_grid(1, 13, 30, 1.5f, 0.5f, 0.0f, 1.0f, 0.0f, 95), false, align);
      check_grid(2, 2, 9, 20, warp_grid(2, 9, 20, -0.7f, 1.2f, 0.02f, 1.0f, 0.0f, 96), false, align);
    }
  }
  SECTION("five channels, a shift") { check_grid(1, 5, 20, 16, warp_grid(1, 20, 16, 1.5f, 0.5f, 0.0f, 1.0f, 0.0f, 92), true); }
  SECTION("one row of samples out of range (no corner inside) beside local ones") {
    auto g = warp_grid(1, 24, 32, 0.6f, 0.3f, 0.0f, 1.0f, 0.0f, 93);
    for (size_t x = 0; x < 32; ++x) g[2 * (5 * 32 + x)] = 7.0f;  // row 5 samples far right: adds nothing
    check_grid(1, 2, 24, 32, g, true);
  }
}
