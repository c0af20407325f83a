// The ninth memory-bandwidth round's kernels give the bits of the kernels they replace
// (HEATNET_MEM9_LEGACY=1) where they add the same values in the same order: odd sizes (which
// keep the old kernels), plane chunks whose windows start mid-texel, and the benchmark's shapes
// in small. Their double references are in the ops' own tests.
#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include "heatnet/ops/pooling.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/test_helpers.hpp"

using namespace heatnet;
using namespace heatnet::test;

namespace {
bool same_bits(const std::function<std::vector<float>()>& run) { return same_bits_as_legacy("HEATNET_MEM9_LEGACY", run); }
}  // namespace

TEST_CASE("adaptive average pooling through texel views keeps its bits") {
  struct Case {
    Shape shape;
    int oh, ow;
  };
  const Case cases[] = {{{2, 3, 13, 17}, 6, 6}, {{2, 3, 12, 20}, 6, 6}, {{4, 5, 32, 128}, 6, 6},
                        {{1, 2, 5, 8}, 7, 3},   {{2, 2, 16, 4}, 3, 5},  {{3, 4, 9, 12}, 3, 2}};
  uint32_t seed = 9100;
  for (int chunks : {0, 1})
    for (const Case& c : cases) {
      INFO("shape " << shape_string(c.shape) << " to " << c.oh << "x" << c.ow << " small chunks " << chunks);
      SmallChunks small(chunks ? uint64_t(c.shape[2] * c.shape[3]) * 5 / 2 : 0);  // windows of two planes
      Tensor x = Tensor::from<float>(c.shape, random_floats(size_t(shape_numel(c.shape)), seed++));
      CHECK(same_bits([&] { return ops::adaptive_avg_pool2d(x, c.oh, c.ow).to_vector<float>(); }));
    }
}
