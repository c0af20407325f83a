#pragma once
// The memory rounds' bit tests of the image filters: one filter (or, for filter_fused.comp, every
// fused variant: Sobel x and y, central difference x, the 3x3 and 5x5 Gaussians) under every
// border, on each shape, whole and in one-sample chunks, gives the same bits with `legacy_env`
// set as without.
#include <catch2/catch.hpp>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <vector>

#include "heatnet/ops/image_filters.hpp"
#include "small_chunks.hpp"
#include "support/op_check.hpp"
#include "support/tensor_values.hpp"
#include "support/test_helpers.hpp"

namespace heatnet::test {

// One filter op `run(x, border)` on each shape under every border, whole and in one-sample
// chunks: the same bits with `legacy_env` set as without.
inline void check_filter_keeps_bits(const char* legacy_env, std::initializer_list<Shape> shapes, uint32_t seed,
                                    const std::function<std::vector<float>(const Tensor&, ops::Border)>& run) {
  for (int chunks : {0, 1})
    for (const Shape& s : shapes)
      for (ops::Border b : {ops::Border::Zero, ops::Border::Replicate, ops::Border::Reflect101}) {
        INFO("shape " << shape_string(s) << " border " << int(b) << " small chunks " << chunks);
        SmallChunks small(chunks ? uint64_t(s[1] * s[2] * s[3]) : 0);  // one sample a window
        Tensor x = Tensor::from<float>(s, random_floats(size_t(shape_numel(s)), seed++));
        CHECK(same_bits_as_legacy(legacy_env, [&] { return run(x, b); }));
      }
}

inline void check_fused_filters_keep_bits(const char* legacy_env, std::initializer_list<Shape> shapes, uint32_t seed) {
  check_filter_keeps_bits(legacy_env, shapes, seed, [](const Tensor& x, ops::Border b) {
    return joined({ops::sobel(x, ops::Axis::X, b), ops::sobel(x, ops::Axis::Y, b),
                   ops::central_difference(x, ops::Axis::X, b), ops::gaussian_blur(x, 3, 0.0, b),
                   ops::gaussian_blur(x, 5, 1.0, b)});
  });
}

}  // namespace heatnet::test
