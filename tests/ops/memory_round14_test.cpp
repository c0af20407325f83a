// The fourteenth memory-bandwidth round's kernels give the bits of the kernels they replace
// (HEATNET_MEM14_LEGACY=1): the fused filters' u64vec4 pair stores (even and odd vec4 widths,
// border row tiles, plane chunks) and the grid-sample local input gradient's wide stores, its
// groups of several lanes' rows (heights that leave groups part empty), its skipped rest
// dispatch (shifts, windows of several displacements) and its shift path streamed down 16 rows
// a lane for up to 4 channels (5 take the 2-row kernel). Their double references
// are in the ops' own tests.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <vector>

#include "heatnet/ops/grid_sample.hpp"
#include "heatnet/ops/image_filters.hpp"
#include "fused_filter_bits.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/tensor_values.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
bool same_bits(const std::function<std::vector<float>()>& run) { return same_bits_as_legacy("HEATNET_MEM14_LEGACY", run); }

// Pixel (x, y) samples (x, y) rotated by `angle` about the centre and moved by (sx, sy) pixels.
std::vector<float> warp(int64_t N, int64_t H, int64_t W, float sx, float sy, float angle) {
  std::vector<float> g(size_t(N * H * W * 2));
  for (int64_t n = 0; n < N; ++n)
    for (int64_t y = 0; y < H; ++y)
      for (int64_t x = 0; x < W; ++x) {
        const float cx = float(x) - 0.5f * float(W - 1), cy = float(y) - 0.5f * float(H - 1);
        const float rx = std::cos(angle) * cx - std::sin(angle) * cy + 0.5f * float(W - 1) + sx;
        const float ry = std::sin(angle) * cx + std::cos(angle) * cy + 0.5f * float(H - 1) + sy;
        const size_t i = size_t(((n * H + y) * W + x) * 2);
        g[i] = (2.0f * rx + 1.0f) / float(W) - 1.0f;
        g[i + 1] = (2.0f * ry + 1.0f) / float(H) - 1.0f;
      }
  return g;
}
}  // namespace

TEST_CASE("the fused filters' pair stores keep their bits") {
  // Even vec4 widths (pair stores) with several tiles, odd ones (vec4 stores), one tile, plane chunks.
  check_fused_filters_keep_bits("HEATNET_MEM14_LEGACY", {{2, 3, 70, 136}, {1, 2, 45, 132}, {1, 5, 9, 40}, {3, 2, 33, 16}, {1, 1, 256, 512}},
                                14100);
}

TEST_CASE("the grid-sample local input gradient's wide stores, groups and skipped rest keep their bits") {
  struct Case {
    Shape s;
    float sx, sy, angle;
  };
  // Shifts (no run listed), a rotation (listed runs), a long shift, heights that are not whole
  // lanes or groups, rows of more than one group, 1-5 channels.
  const Case cases[] = {{{2, 3, 37, 48}, 2.56f, -1.28f, 0.0f}, {{1, 2, 9, 16}, -1.5f, 0.7f, 0.0f},
                        {{2, 3, 37, 48}, 0.4f, 0.7f, 0.03f},   {{1, 2, 40, 64}, 12.0f, -11.0f, 0.0f},
                        {{1, 3, 20, 560}, 1.3f, 2.2f, 0.0f},   {{1, 1, 256, 512}, 2.56f, -1.28f, 0.0f},
                        {{1, 4, 24, 32}, -0.6f, 0.3f, 0.0f},   {{1, 5, 21, 40}, 0.8f, -2.4f, 0.0f}};
  uint32_t seed = 14200;
  for (const Case& c : cases)
    for (bool align : {false, true}) {
      INFO("shape " << shape_string(c.s) << " shift " << c.sx << ", " << c.sy << " angle " << c.angle << " align " << align);
      const Shape& s = c.s;
      Tensor go = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      Tensor grid = Tensor::from<float>({s[0], s[2], s[3], 2}, warp(s[0], s[2], s[3], c.sx, c.sy, c.angle));
      CHECK(same_bits([&] { return ops::grid_sample_backward_input(go, grid, s, align).to_vector<float>(); }));
      CHECK(ops::detail::grid_sample_last_input_was_local());
    }
}
