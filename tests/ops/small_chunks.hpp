#pragma once
// Caps binding windows at `elements` for one scope so op tests reach their chunked paths
// (element chunks, sample chunks, plane chunks) with small tensors.
#include <cstdint>

#include "heatnet/ops/elementwise.hpp"

namespace heatnet::test {

struct SmallChunks {
  explicit SmallChunks(uint64_t elements) { ops::detail::set_chunk_elements_for_testing(elements); }
  ~SmallChunks() { ops::detail::set_chunk_elements_for_testing(0); }
  SmallChunks(const SmallChunks&) = delete;
  SmallChunks& operator=(const SmallChunks&) = delete;
};

}  // namespace heatnet::test
