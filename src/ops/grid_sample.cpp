#include "heatnet/ops/grid_sample.hpp"

#include <string>
#include <vector>

#include "launch.hpp"
#include "ops/env_switch.hpp"
#include "ops/texel_input.hpp"

namespace heatnet::ops {
namespace {

// HEATNET_GRID_SAMPLE_LEGACY=1 (read on every call) runs the kernels the texel and local paths
// replaced: the oracle of the bit tests and of before/after runs.
bool legacy() { return detail::env_switch("HEATNET_GRID_SAMPLE_LEGACY"); }

// bilinear.glsl's push block.
struct Push {
  uint32_t N, C, Hin, Win, Hout, Wout, align_corners, count;
};
struct ScanPush {
  uint32_t T, blocks, trips;
};
struct SortPush {
  uint32_t T, mode, d, gate, chunk, group;
};
struct GatherPush {
  Push p;
  uint32_t first_entry, trips;
};
constexpr uint64_t kScanBlock = 256;  // BLOCK in scan.comp
constexpr uint64_t kSortGroup = 64;   // keys an invocation of bucket_sort.comp's chunk sorts (x4 for chunks <= 128)
constexpr uint64_t kMergeGroup = 4096;  // and of its merge steps (one exchange a key: 4096 trips)
// llvmpipe ends an invocation's loops after 65,535 iterations in total; no invocation here loops
// more than kMaxLoopTrips times: scan_top over <= kMaxLoopTrips blocks, the gather in passes of
// kMaxLoopTrips entries, the sort's chunks of kSortChunk keys (chunk^2 / 2 + GROUP trips).
constexpr uint64_t kMaxLoopTrips = 32768;
constexpr uint32_t kSortChunk = 128;
struct LoopLimits {
  uint32_t sort_chunk = kSortChunk;
  uint64_t gather_trips = kMaxLoopTrips, scan_blocks = kMaxLoopTrips;
};
LoopLimits& loop_limits() {
  static LoopLimits l;
  return l;
}

Push check(const Shape& input, const Tensor& grid, bool align, const char* op) {
  detail::check_dtype(grid, DType::F32, op, "grid");
  detail::require(input.size() == 4, op, "input must be (N, C, H, W), got " + shape_string(input));
  detail::require(grid.rank() == 4 && grid.dim(3) == 2 && grid.dim(0) == input[0], op,
                  "grid must be (N, Hout, Wout, 2) with the input's N, got " + shape_string(grid.shape()) +
                      " for input " + shape_string(input));
  detail::require(input[2] > 0 && input[3] > 0, op, "input has an empty image: " + shape_string(input));
  // forward.comp loops over C with 4 corners each (5 C + 4 trips): keep it within the limit
  detail::require(5 * uint64_t(input[1]) + 4 <= kMaxLoopTrips, op,
                  "input has " + std::to_string(input[1]) + " channels; the per-pixel channel loop allows at most " +
                      std::to_string((kMaxLoopTrips - 4) / 5) + " (llvmpipe's loop limit)");
  detail::require(uint64_t(grid.dim(1)) * uint64_t(grid.dim(2)) * 4 < (uint64_t(1) << 32), op,
                  "output image too large for the gradient's 32-bit keys");
  return {detail::u32(input[0]), detail::u32(input[1]), detail::u32(input[2]), detail::u32(input[3]),
          detail::u32(grid.dim(1)), detail::u32(grid.dim(2)), align, detail::u32(grid.dim(0) * grid.dim(1) * grid.dim(2))};
}

Shape out_shape(const Push& p) { return {p.N, p.C, p.Hout, p.Wout}; }

// forward_runs.comp: kRunOutputs outputs of a row a lane. forward_runs_rest.comp takes as many
// listed runs an invocation as the loop limit allows (a run loops at most 43 C + 1 times, all
// its loops counted), so its dispatch stays small when few runs or none are listed.
constexpr uint32_t kRunOutputs = 8;
uint64_t rest_runs_per_invocation(uint64_t trips_a_run) { return std::max<uint64_t>(kMaxLoopTrips / trips_a_run, 1); }
bool runs_fit(const Tensor& in, const Tensor& grid, const Push& p) {
  return !legacy() && p.Wout % kRunOutputs == 0 && p.Win % 4 == 0 && p.C <= 512 &&
         detail::texel_views_ok({in.span(), grid.span()}, 16) && detail::texel_views_ok({in.span()}, 4);  // also r32f
}

// A runs pass (forward_runs.comp, backward_grid_runs.comp): `kernel` over every run of
// kRunOutputs outputs of a row, listing the runs that are not local, then its "_rest" kernel
// over the listed ones, `rest_trips` loop trips a run. Both get the list as their last binding.
void dispatch_runs(const Tensor& on, const Push& p, const std::string& kernel, std::vector<gpu::Arg> args,
                   std::vector<gpu::Arg> rest_args, uint64_t rest_trips) {
  gpu::Device& dev = detail::device_of(on);
  gpu::Stream& st = dev.stream();
  const uint32_t runs_row = p.Wout / kRunOutputs;
  const uint64_t runs = uint64_t(runs_row) * p.Hout * p.N;
  Tensor rest(dev, {int64_t(runs + 1)}, DType::I32);
  st.fill(rest.slice_rows(0, 1).span(), 0);
  args.push_back(rest.span());
  rest_args.push_back(rest.span());
  st.dispatch_raw(dev.kernels().get(kernel), args, &p, sizeof(p), gpu::Groups{(runs_row + 63) / 64, p.Hout, p.N});
  gpu::Kernel& kr = dev.kernels().get(kernel + "_rest");
  const uint64_t per = rest_runs_per_invocation(rest_trips);
  st.dispatch_raw(kr, rest_args, &p, sizeof(p), st.groups_for(kr, (runs + per - 1) / per));
}

void check_grad_out(const Tensor& g, const Push& p, const char* op) {
  detail::check_dtype(g, DType::F32, op, "grad_out");
  detail::require(g.shape() == out_shape(p), op,
                  "grad_out must be " + shape_string(out_shape(p)) + ", got " + shape_string(g.shape()));
}

// The input gradient of one batch piece into `gin`: lists of (output pixel, corner) per input
// pixel t = (n, y, x) by count, scan, place and sort, then the gather.
void gather_input(const Tensor& grad_out, const Tensor& grid, const Tensor& gin, const Push& push) {
  gpu::Device& dev = detail::device_of(grid);
  const LoopLimits& lim = loop_limits();
  uint64_t T = uint64_t(push.N) * push.Hin * push.Win, blocks = (T + kScanBlock - 1) / kScanBlock;
  detail::require(blocks <= lim.scan_blocks, "grid_sample_backward_input",
                  "internal: scan over " + std::to_string(blocks) + " blocks exceeds the loop limit");
  uint64_t nkeys = uint64_t(push.count) * 4;
  Tensor cnt(dev, {int64_t(T)}, DType::I32), offset(dev, {int64_t(T + 1)}, DType::I32);
  Tensor block_sum(dev, {int64_t(blocks)}, DType::I32);
  // The longest count, the number of lists longer than one gather pass, and those lists' pixels
  // (at most nkeys / (gather_trips + 1) of them).
  const uint64_t max_long = nkeys / (lim.gather_trips + 1);
  Tensor longest_count(dev, {int64_t(2 + max_long)}, DType::I32);
  Tensor keys(dev, {std::max<int64_t>(int64_t(nkeys), 1)}, DType::I32);
  Tensor owner(dev, {std::max<int64_t>(int64_t(nkeys), 1)}, DType::I32);
  dev.stream().fill(cnt.span(), 0);
  dev.stream().fill(longest_count.span(), 0);
  detail::launch(grid, "grid_sample/bucket_count", {grid.span(), cnt.span()}, push, push.count);
  ScanPush sp{detail::u32(int64_t(T)), detail::u32(int64_t(blocks)), detail::u32(int64_t(lim.gather_trips))};
  detail::launch(grid, "grid_sample/scan_sums", {cnt.span(), block_sum.span(), longest_count.span()}, sp, blocks);
  detail::launch(grid, "grid_sample/scan_top", {cnt.span(), block_sum.span()}, sp, 1);
  detail::launch(grid, "grid_sample/scan_apply", {cnt.span(), block_sum.span(), offset.span()}, sp, blocks);
  detail::launch(grid, "grid_sample/bucket_place",
                 {grid.span(), cnt.span(), offset.span(), keys.span(), owner.span()}, push, push.count);
  // Bitonic merge sort of every list in bounded steps (bucket_sort.comp). A list holds at most
  // one corner of each output pixel of its sample, so at most Hout * Wout keys; the steps a
  // shorter longest list (counted by scan_sums) does not need return at once.
  const uint64_t longest = uint64_t(push.Hout) * push.Wout;
  const uint32_t chunk = lim.sort_chunk;
  auto sort_step = [&](uint32_t mode, uint64_t d, uint64_t gate) {
    // A chunk sort's invocation meets at most group / chunk + 1 chunk starts of about chunk^2 / 2
    // trips each: 256 keys stay under the loop limit for chunks up to 128.
    const uint64_t group = mode != 0 ? kMergeGroup : chunk <= 128 ? 4 * kSortGroup : kSortGroup;
    SortPush s{sp.T, mode, detail::u32(int64_t(d)), detail::u32(int64_t(gate)), chunk, detail::u32(int64_t(group))};
    detail::launch(grid, "grid_sample/bucket_sort", {offset.span(), owner.span(), keys.span(), longest_count.span()}, s,
                   (nkeys + group - 1) / group);
  };
  sort_step(0, 0, 1);
  for (uint64_t B = chunk; B < longest; B *= 2) {  // merge sorted blocks of B into blocks of 2B
    sort_step(1, B, B);
    for (uint64_t d = B / 2; d >= chunk; d /= 2) sort_step(2, d, B);
    sort_step(0, 0, B);
  }
  // The first pass: one invocation per pixel and four channels (gather_input_quads); the later
  // ones: per long list and channel.
  GatherPush gp{push, 0, detail::u32(int64_t(lim.gather_trips))};
  gp.p.count = detail::u32(int64_t(T * ((push.C + 3) / 4)));
  for (uint64_t first = 0; first == 0 || first < longest; first += lim.gather_trips) {
    gp.first_entry = detail::u32(int64_t(first));
    if (first > 0) gp.p.count = detail::u32(int64_t(max_long * push.C));  // the long lists only
    if (gp.p.count == 0) break;
    detail::launch(grid, first == 0 ? "grid_sample/gather_input_quads" : "grid_sample/gather_input",
                   {grad_out.span(), grid.span(), offset.span(), keys.span(), gin.span(), longest_count.span()}, gp,
                   gp.p.count);
  }
}

// The local path (gather_local.comp) for same-size grids whose samples stay near their pixel
// (a shift or a mild warp): per-column displacement ranges, per-tile windows and a flag set
// where some sample is too far from its tile, then, where none is, the windowed gather.
// Whether it applies is known on the device only, and recording the sorted gather's ~70
// dispatches for them to return at once cost more than the local gather itself (measured:
// 10 ms on the bench shape), so the host reads the flag: this is the one op that syncs.
bool last_input_local = false;  // for grid_sample_last_input_was_local
constexpr uint32_t kLocalTile = 16;  // TILE in local_boxes/local_route/gather_local.comp
constexpr uint32_t kStreamRows = 16, kStreamChannels = 4;  // ROWS and CMAX in gather_local_stream.comp
// gather_local_rest.comp loops at most C (1 + 78 x 9) + 1 times a run (windows of at most
// 13 x 6 samples with MAX_SPREAD 4 in local_route.comp; C <= 32 leaves one run an invocation).
constexpr uint64_t kLocalRestTrips = 703;
struct RoutePush {
  uint32_t runs, tiles_x, tiles_y;  // runs: W / 8
};
struct LocalPush {
  Push p;
  uint32_t tiles_x, tiles_y;
};
bool local_path_fits(const Tensor& grad_out, const Tensor& grid, const Push& p) {
  return !legacy() && p.Hin == p.Hout && p.Win == p.Wout && p.Win % 8 == 0 && p.C <= 32 &&
         detail::texel_views_ok({grad_out.span(), grid.span()}, 16);
}
// Records the local gather into `gin` and returns true, or returns false (nothing written).
bool local_input(const Tensor& grad_out, const Tensor& grid, const Tensor& gin, const Push& p) {
  gpu::Device& dev = detail::device_of(grid);
  gpu::Stream& s = dev.stream();
  const uint32_t ty = (p.Hout + kLocalTile - 1) / kLocalTile, tx = (p.Wout + kLocalTile - 1) / kLocalTile;
  Tensor boxes(dev, {int64_t(p.N) * ty * (p.Wout / 8), 4}, DType::I32), window(dev, {int64_t(p.N) * ty * tx, 4}, DType::I32);
  // One small control tensor, zeroed by one fill: local_route's flag, then the count and the
  // runs gather_local lists for gather_local_rest.
  const uint64_t runs = uint64_t(p.N) * p.Hin * (p.Win / 8);
  Tensor ctl(dev, {int64_t(runs + 2)}, DType::I32);
  s.fill(ctl.slice_rows(0, 2).span(), 0);
  s.dispatch(dev.kernels().get("grid_sample/local_boxes"), {detail::vec4_texels(grid.span()), boxes.span()}, p,
             gpu::Groups{(p.Wout / 8 + 63) / 64, ty, p.N});
  // HEATNET_MEM14_LEGACY=1: the route without its bit for listed runs, the gather with a
  // u64vec2 store a vec4 and one lanes' row a group (the same bits).
  const bool mem14 = !detail::mem14_legacy();
  s.dispatch(dev.kernels().get(mem14 ? "grid_sample/local_route_mixed" : "grid_sample/local_route"),
             {boxes.span(), window.span(), ctl.span()}, RoutePush{p.Wout / 8, tx, ty}, gpu::Groups{(tx + 63) / 64, ty, p.N});
  const int32_t flag = ctl.slice_rows(0, 1).to_vector<int32_t>()[0];  // the sync: see above
  if ((flag & 1) != 0) return false;
  const bool wide = mem14 && dev.profile().int64;
  const std::vector<gpu::Arg> args{detail::vec4_texels(grad_out.span()), detail::vec4_texels(grid.span()), window.span(),
                                   gin.span(), ctl.span()};
  const LocalPush lp{p, tx, ty};
  // C <= 4 with 64-bit stores: the shift path streamed down 16 rows a lane (the same bits).
  if (wide && p.C <= kStreamChannels) {
    s.dispatch_raw(dev.kernels().get("grid_sample/gather_local_stream", {gpu::SpecConstant::u32(0, p.C)}), args, &lp,
                   sizeof(lp), gpu::Groups{(p.Win / 8 + 63) / 64, (p.Hin + kStreamRows - 1) / kStreamRows, p.N});
  } else {
    const uint32_t rows = 2;  // ROWS in gather_local.comp (4 spilled: no faster)
    const uint32_t group_rows = wide ? 4 : 1;  // GROUP_ROWS of gather_local_64w
    const uint32_t lane_rows = (p.Hin + rows - 1) / rows;
    s.dispatch_raw(dev.kernels().get(wide ? "grid_sample/gather_local_64w"
                                     : dev.profile().int64 ? "grid_sample/gather_local_64" : "grid_sample/gather_local"),
                   args, &lp, sizeof(lp),
                   gpu::Groups{(p.Win / 8 + 63) / 64, (lane_rows + group_rows - 1) / group_rows, p.N});
  }
  if (mem14 && (flag & 2) == 0) return true;  // every window one displacement: no run listed
  gpu::Kernel& kr = dev.kernels().get("grid_sample/gather_local_rest");
  const uint64_t per = rest_runs_per_invocation(kLocalRestTrips * p.C + 2);
  s.dispatch(kr, {detail::vec4_texels(grad_out.span()), detail::vec4_texels(grid.span()), window.span(), gin.span(), ctl.span()},
             LocalPush{p, tx, ty}, s.groups_for(kr, (runs + per - 1) / per));
  return true;
}

// The grid gradient by runs of kRunOutputs outputs a lane (backward_grid_runs.comp), its runs
// that are not local listed and done by backward_grid_runs_rest.comp, as the forward's.
bool last_grid_runs = false;  // for grid_sample_last_grid_was_runs
bool grid_runs_fit(const Tensor& grad_out, const Tensor& in, const Tensor& grid, const Push& p) {
  return runs_fit(in, grid, p) && detail::texel_views_ok({grad_out.span()}, 16) && detail::texel_views_ok({grad_out.span()}, 4);
}
void backward_grid_runs(const Tensor& grad_out, const Tensor& in, const Tensor& grid, const Tensor& gg, const Push& p) {
  // a listed run loops at most 8 C + 44 times, all its loops counted
  dispatch_runs(grid, p, "grid_sample/backward_grid_runs",
                {detail::vec4_texels(grad_out.span()), detail::vec4_texels(in.span()), detail::vec4_texels(grid.span()), gg.span()},
                {detail::float_texels(grad_out.span()), detail::float_texels(in.span()), detail::vec4_texels(grid.span()), gg.span()},
                8 * uint64_t(p.C) + 45);
}

}  // namespace

Tensor grid_sample(const Tensor& input, const Tensor& grid, bool align) {
  const char* op = "grid_sample";
  detail::check_dtype(input, DType::F32, op, "input");
  Push push = check(input.shape(), grid, align, op);
  Tensor out(detail::device_of(input), out_shape(push));
  if (push.C == 0) return out;
  detail::for_pieces(input.dim(0), detail::batch_rows(op, {&input, &grid, &out}), [&](int64_t b, int64_t e) {
    Tensor is = input.slice_rows(b, e), gs = grid.slice_rows(b, e), os = out.slice_rows(b, e);
    Push p = push;
    p.N = detail::u32(e - b);
    p.count = detail::u32(gs.numel() / 2);
    // Runs of kRunOutputs outputs a lane through texel views (forward_runs.comp), the runs
    // that are not local listed and done by forward_runs_rest.comp.
    if (runs_fit(is, gs, p)) {
      dispatch_runs(input, p, "grid_sample/forward_runs",
                    {detail::float_texels(is.span()), detail::vec4_texels(gs.span()), os.span(), detail::vec4_texels(is.span())},
                    {detail::float_texels(is.span()), detail::vec4_texels(gs.span()), os.span()}, 43 * uint64_t(p.C) + 1);
    } else {
      detail::launch(input, "grid_sample/forward", {is.span(), gs.span(), os.span()}, p, p.count);
    }
  });
  return out;
}

Tensor grid_sample_backward_grid(const Tensor& grad_out, const Tensor& input, const Tensor& grid, bool align) {
  const char* op = "grid_sample_backward_grid";
  detail::check_dtype(input, DType::F32, op, "input");
  Push push = check(input.shape(), grid, align, op);
  check_grad_out(grad_out, push, op);
  Tensor gg(detail::device_of(grid), grid.shape());
  detail::for_pieces(grid.dim(0), detail::batch_rows(op, {&input, &grid, &grad_out}), [&](int64_t b, int64_t e) {
    Tensor os = grad_out.slice_rows(b, e), is = input.slice_rows(b, e), gs = grid.slice_rows(b, e);
    Tensor ggs = gg.slice_rows(b, e);
    Push p = push;
    p.N = detail::u32(e - b);
    p.count = detail::u32(gs.numel() / 2);
    last_grid_runs = grid_runs_fit(os, is, gs, p);
    if (last_grid_runs)
      backward_grid_runs(os, is, gs, ggs, p);
    else
      detail::launch(grid, "grid_sample/backward_grid", {os.span(), is.span(), gs.span(), ggs.span()}, p, p.count);
  });
  return gg;
}

Tensor grid_sample_backward_input(const Tensor& grad_out, const Tensor& grid, const Shape& input_shape, bool align) {
  const char* op = "grid_sample_backward_input";
  Push push = check(input_shape, grid, align, op);
  check_grad_out(grad_out, push, op);
  Tensor gin(detail::device_of(grid), input_shape);
  if (gin.numel() == 0) return gin;
  if (push.count == 0) {  // nothing sampled the input
    detail::stream_of(grid).fill(gin.span(), 0);
    return gin;
  }
  uint64_t key_bytes = uint64_t(grid.dim(1) * grid.dim(2)) * 4 * sizeof(uint32_t);  // 4 corners per output pixel
  // scan_top loops over the pixels' blocks of kScanBlock: at most scan_blocks of them a piece.
  const uint64_t plane = uint64_t(input_shape[2]) * uint64_t(input_shape[3]);
  const uint64_t max_pixels = kScanBlock * loop_limits().scan_blocks;
  detail::require(plane <= max_pixels, op,
                  "input image of " + std::to_string(plane) + " pixels exceeds the " + std::to_string(max_pixels) +
                      " pixels one sample's gradient lists can index within llvmpipe's loop limit");
  const int64_t rows = std::min<int64_t>(detail::batch_rows(op, {&grid, &grad_out, &gin}, 2 * key_bytes),
                                         int64_t(max_pixels / plane));
  detail::for_pieces(grid.dim(0), rows, [&](int64_t b, int64_t e) {
    Push p = push;
    p.N = detail::u32(e - b);
    p.count = detail::u32((e - b) * grid.dim(1) * grid.dim(2));
    Tensor go = grad_out.slice_rows(b, e), gs = grid.slice_rows(b, e), gi = gin.slice_rows(b, e);
    last_input_local = local_path_fits(go, gs, p) && local_input(go, gs, gi, p);
    if (!last_input_local) gather_input(go, gs, gi, p);
  });
  return gin;
}

namespace detail {
bool grid_sample_last_input_was_local() { return last_input_local; }
bool grid_sample_last_grid_was_runs() { return last_grid_runs; }
void set_grid_sample_loop_limits_for_testing(uint32_t sort_chunk, uint64_t gather_trips, uint64_t scan_blocks) {
  LoopLimits& l = loop_limits();
  l.sort_chunk = sort_chunk ? sort_chunk : kSortChunk;
  l.gather_trips = gather_trips ? gather_trips : kMaxLoopTrips;
  l.scan_blocks = scan_blocks ? scan_blocks : kMaxLoopTrips;
}
}  // namespace detail

}  // namespace heatnet::ops
