#pragma once
// torch.nn.functional.grid_sample(input, grid, mode='bilinear', padding_mode='zeros',
// align_corners) for float32 NCHW input and an (N, Hout, Wout, 2) grid of (x, y) in [-1, 1],
// with both gradients. Deterministic: no float atomics. The gradient to the input is a
// gather: each input pixel lists the (output pixel, corner) pairs that sample it (integer
// atomics count and place them, a per-pixel sort puts each list in a fixed order), then sums
// weight * grad_out over its list in that order, so the bits never change from run to run.
// Same-size grids whose samples stay within a few pixels of their own (a shift or a mild warp)
// take a local gather with the same order and bits instead, on every device (measured on
// lavapipe only); finding out reads one flag from the device (a sync), the one op that does.
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

Tensor grid_sample(const Tensor& input, const Tensor& grid, bool align_corners = false);
// d/d input: (N, C, H, W) with H, W the input's (passed as the shape, the values are not needed).
Tensor grid_sample_backward_input(const Tensor& grad_out, const Tensor& grid, const Shape& input_shape,
                                  bool align_corners = false);
// d/d grid: (N, Hout, Wout, 2).
Tensor grid_sample_backward_grid(const Tensor& grad_out, const Tensor& input, const Tensor& grid,
                                 bool align_corners = false);

namespace detail {
// Lowers the input gradient's loop limits (sort chunk, gather pass length, scan blocks per
// piece; 0 restores the default) so tests reach the split paths with small tensors.
void set_grid_sample_loop_limits_for_testing(uint32_t sort_chunk, uint64_t gather_trips, uint64_t scan_blocks);
// Whether the last grid_sample_backward_input's last batch piece took the local gather (true)
// or the sorted one, so tests can tell which path they covered.
bool grid_sample_last_input_was_local();
// Whether the last grid gradient took the texel runs (backward_grid_runs.comp), for the tests.
bool grid_sample_last_grid_was_runs();
}  // namespace detail

}  // namespace heatnet::ops
