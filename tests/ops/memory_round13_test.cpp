// The thirteenth memory-bandwidth round's kernels give the bits of the kernels they replace
// (HEATNET_MEM13_LEGACY=1), adding the same values in the same order: border row tiles above
// and below interior ones (and none between), every border, plane chunks. Their double
// references are in the ops' own tests.
#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include "heatnet/ops/image_filters.hpp"
#include "heatnet/ops/resize.hpp"
#include "fused_filter_bits.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/tensor_values.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
bool same_bits(const std::function<std::vector<float>()>& run) { return same_bits_as_legacy("HEATNET_MEM13_LEGACY", run); }
}  // namespace

TEST_CASE("central difference along y streamed keeps its bits") {
  check_filter_keeps_bits("HEATNET_MEM13_LEGACY",
                          {{1, 3, 37, 132}, {2, 1, 70, 68}, {1, 2, 9, 4}, {1, 1, 1, 8}, {1, 1, 2, 4}, {2, 3, 256, 64}},
                          13100, [](const Tensor& x, ops::Border b) {
                            return ops::central_difference(x, ops::Axis::Y, b).to_vector<float>();
                          });
}

TEST_CASE("the exact x2 resize forward with two quads a lane keeps its bits") {
  // One vec4 wide (both edges in one lane), one row high, several bands, plane chunks.
  const Shape shapes[] = {{1, 1, 1, 4}, {3, 2, 5, 4}, {1, 3, 16, 64}, {2, 2, 33, 8}, {1, 2, 40, 12}};
  uint32_t seed = 13200;
  for (int chunks : {0, 1})
    for (const Shape& s : shapes) {
      INFO("shape " << shape_string(s) << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(4 * s[2] * s[3]) * 5 / 2 : 0);  // windows of two and a half output planes
      Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
      CHECK(same_bits([&] { return ops::resize_bilinear(x, 2 * s[2], 2 * s[3]).to_vector<float>(); }));
    }
}

TEST_CASE("the fused filters' edge blocks flattened over planes keep their bits") {
  // Several planes and tiles (edge lanes crossing planes within a group), one tile, narrow
  // images (every lane folds x, the plane from z), every fused variant and border, plane chunks.
  check_fused_filters_keep_bits("HEATNET_MEM13_LEGACY", {{2, 3, 70, 132}, {1, 5, 9, 40}, {3, 2, 33, 16}, {1, 2, 9, 4}, {2, 33, 20, 24}},
                                13300);
}
