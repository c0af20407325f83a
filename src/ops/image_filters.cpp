#include "heatnet/ops/image_filters.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <string>

#include "launch.hpp"
#include "ops/op_checks.hpp"
#include "env_switch.hpp"
#include "ops/texel_input.hpp"

namespace heatnet::ops {
namespace {

struct Push {
  uint32_t W, H, count;
  int32_t radius;
  uint32_t border;
};

Tensor run(const Tensor& x, const std::vector<float>& taps, Axis axis, Border border, bool adjoint, const char* op) {
  detail::check_dtype(x, DType::F32, op, "input");
  detail::check_rank(x, 4, op, "input");
  detail::require(taps.size() % 2 == 1, op, "the filter needs an odd number of taps, got " + std::to_string(taps.size()));
  // Taps are written by recorded fills, not an upload: an upload into recycled memory would
  // wait on the host for the memory's last GPU use.
  Tensor k(detail::device_of(x), {int64_t(taps.size())});
  for (size_t i = 0; i < taps.size(); ++i)
    detail::stream_of(x).fill(k.span().sub(i * 4, 4), std::bit_cast<uint32_t>(taps[i]));
  {  // filter1d.comp: 2r + 1 taps, each folding into the line (reflect-101) up to r / (L - 1) + 1
     // times; the adjoint adds the border outputs' folded taps (about r^2 a border).
    const uint64_t r = taps.size() / 2, L = uint64_t(axis == Axis::Y ? x.dim(2) : x.dim(3));
    const uint64_t folds = border == Border::Reflect101 && L > 1 ? r / (L - 1) + 2 : 1;
    const uint64_t trips = adjoint ? (2 * r + 1) + (border == Border::Zero ? 0 : 2 * r * (r + 1) * folds)
                                   : (2 * r + 1) * folds;
    detail::require(trips <= detail::kMaxLoopTrips, op,
                    std::to_string(taps.size()) + " taps on lines of " + std::to_string(L) + " need up to " +
                        std::to_string(trips) + " loop iterations in one invocation, more than the " +
                        std::to_string(detail::kMaxLoopTrips) + " llvmpipe's loop limit allows");
  }
  Tensor out(detail::device_of(x), x.shape());
  static const char* names[2][2] = {{"image_filters/filter_x", "image_filters/filter_y"},
                                    {"image_filters/filter_x_adjoint", "image_filters/filter_y_adjoint"}};
  detail::for_pieces(x.dim(0), detail::batch_rows(op, {&x}), [&](int64_t b, int64_t e) {
    Tensor xs = x.slice_rows(b, e), os = out.slice_rows(b, e);
    Push push{detail::u32(x.dim(3)), detail::u32(x.dim(2)), detail::u32(xs.numel()), int32_t(taps.size() / 2),
              uint32_t(border)};
    detail::launch(x, names[adjoint][axis == Axis::Y], {xs.span(), k.span(), os.span()}, push, uint64_t(xs.numel()));
  });
  return out;
}

// The vec4 kernels (filter_x_quads.comp, filter_y_quads.comp): a lane's block along x, rows
// along y, as their -DWT and -DM.
constexpr uint32_t kQuadBlock = 8, kQuadRows = 16;

// The vec4 kernels read their input through an rgba32f texel view (their -DTEXEL variants,
// ops/texel_input.hpp; Sobel x 40 -> 113% of the shader copy per CPU-second, the same bits)
// where every batch slice's view is allowed.
bool texel_input(const Tensor& x, int64_t rows) {
  const uint64_t row = uint64_t(x.numel() / std::max<int64_t>(x.dim(0), 1)) * 4;
  for (int64_t b = 0; b < x.dim(0); b += rows)
    if (!detail::texel_views_ok({x.slice_rows(b, std::min(b + rows, x.dim(0))).span()}, 16)) return false;
  return row % 16 == 0;
}
gpu::Arg input_arg(const Tensor& x, bool texel) { return texel ? detail::vec4_texels(x.span()) : gpu::Arg(x.span()); }

struct XPush {
  uint32_t W4, rows;
  int32_t A, S;
  uint32_t border, b0, b1, in_W4;
};
struct PadPush {
  uint32_t W4, rows;
  int32_t A;
  uint32_t P4, border, j0, n0, j1, n;
};

// From this many tap quads on, the x pass first pads its rows (pad_x_quads.comp) and runs every
// block as an interior one. The 51-tap blur's border kernel (14 quads) took 467 of its 1048 ms
// of device time (HEATNET_PROFILE, bench shape) for an eighth of the x outputs; a copy costs far
// less than that, but doubles the traffic of a few-tap, memory-bound pass. Measured at 14 quads
// only (1.14x); 6 is a guess between the 3-tap passes and the 51-tap one.
constexpr uint64_t kPadMinQuads = 6;
constexpr uint64_t kUboTapQuads = 256;  // filter_x_quads_padded's -DUBO_TAPS
// HEATNET_FILTER_PAD_LEGACY=1: border blocks through the -DBORDER kernel whatever the taps (read
// on every call, for the bit tests).
bool legacy_pad() { return detail::env_switch("HEATNET_FILTER_PAD_LEGACY"); }
struct YPush {
  uint32_t W4, H, planes;
  int32_t r, S;
  uint32_t border, t0, t1;
};

bool legacy_filters() {  // HEATNET_FILTER_LEGACY=1: filter1d.comp's scalar passes only (benchmarks)
  static const bool on = detail::env_switch("HEATNET_FILTER_LEGACY");
  return on;
}

// Taps four at a time, `lead` zeros first and zeros after up to a multiple of 4.
Tensor tap_quads(const Tensor& on, const std::vector<float>& taps, size_t lead, size_t min_quads = 0) {
  const size_t n = std::max((lead + taps.size() + 3) / 4 * 4, 4 * min_quads);
  Tensor k(detail::device_of(on), {int64_t(n)});
  gpu::Stream& s = detail::stream_of(on);
  s.fill(k.span(), 0u);
  for (size_t i = 0; i < taps.size(); ++i) s.fill(k.span().sub((lead + i) * 4, 4), std::bit_cast<uint32_t>(taps[i]));
  return k;
}

// The blocks (or row tiles) b in [0, n) with b * size in [lo, hi]: those whose reads stay inside.
struct Split {
  uint64_t lo, hi;
};
Split interior(int64_t lo, int64_t hi, int64_t size, uint64_t n) {
  const int64_t first = (std::max<int64_t>(lo, 0) + size - 1) / size, last = hi < 0 ? -1 : hi / size;
  const uint64_t a = uint64_t(std::min<int64_t>(first, int64_t(n)));
  return {a, std::max(a, uint64_t(std::clamp<int64_t>(last + 1, 0, int64_t(n))))};
}

// The vec4 path when x is (N, C, H, W) float32 with W a multiple of 4, its binding starts on a
// vec4 and a reflect-101 border folds at most once; an undefined tensor otherwise (the caller
// runs filter1d.comp). Results are filter1d.comp's bit for bit (same taps, same order).
Tensor run_quads(const Tensor& x, const std::vector<float>& taps, Axis axis, Border border, const char* op) {
  if (legacy_filters() || x.rank() != 4 || x.dtype() != DType::F32 || x.dim(3) % 4 != 0 || x.numel() == 0 ||
      taps.size() % 2 == 0)
    return {};
  if ((x.storage()->offset() + x.offset()) % 16 != 0) return {};
  gpu::Device& dev = detail::device_of(x);
  const uint64_t W = uint64_t(x.dim(3)), H = uint64_t(x.dim(2)), W4 = W / 4, r = taps.size() / 2;
  // border_map.glsl folds once: reflect-101 needs the radius within L - 1.
  const uint64_t L = axis == Axis::X ? W : H;
  if (border == Border::Reflect101 && L > 1 && r > L - 1) return {};
  // Along x: A vec4s left of a block its taps reach, S tap quads; with S >= kPadMinQuads the
  // padded rows (P4 vec4s: every block's reads, -A .. blocks WT + S - 1 - A, shifted by A) bound
  // the batch slices too.
  const uint64_t A = (r + 3) / 4, SX = (4 * A - r + taps.size() + 3) / 4, blocks = (W4 + kQuadBlock - 1) / kQuadBlock,
                 P4 = blocks * kQuadBlock + SX;
  const uint64_t padded_sample = uint64_t(x.dim(1) * x.dim(2)) * P4 * 16;
  const bool pad = axis == Axis::X && SX >= kPadMinQuads && !legacy_pad() && padded_sample <= dev.profile().max_storage_range;
  const int64_t rows = detail::batch_rows(op, {&x}, pad ? padded_sample : 0);
  const uint64_t planes = uint64_t(std::min(rows, x.dim(0)) * x.dim(1));
  const auto& maxg = dev.profile().max_workgroup_count;
  Tensor out(dev, x.shape());
  const bool texel = texel_input(x, rows);
  const std::string tx = texel ? "_texel" : "";
  auto src = [&](const Tensor& t) { return input_arg(t, texel); };
  if (axis == Axis::X) {
    const uint64_t S = SX;
    if (S > detail::kMaxLoopTrips || (planes * H + 7) / 8 > maxg[1]) return {};
    // The padded pass's tap quads from a uniform buffer of kUboTapQuads (filter_x_quads.comp's
    // -DUBO_TAPS; HEATNET_MEM14_LEGACY=1: the storage-buffer kernel, the same bits).
    const bool ubo_taps = pad && S <= kUboTapQuads && !detail::mem14_legacy() &&
                          kUboTapQuads * 16 <= dev.profile().max_uniform_range;
    Tensor k = tap_quads(x, taps, 4 * A - r, ubo_taps ? kUboTapQuads : 0);
    // Interior blocks: the first vec4 read, b WT - A, at least 0; the last, b WT + WT + S - 1 - A, below W4.
    const Split in = interior(int64_t(A), int64_t(W4) - int64_t(kQuadBlock + S) + int64_t(A), kQuadBlock, blocks);
    gpu::Kernel& inner = dev.kernels().get("image_filters/filter_x_quads" + tx);
    gpu::Kernel& edge = dev.kernels().get("image_filters/filter_x_quads" + tx + "_border");
    // In vec4 columns: [0, c0) and [c1, W4) border, [c0, c1) interior.
    const uint64_t c0 = in.lo * kQuadBlock, c1 = std::min<uint64_t>(in.hi * kQuadBlock, W4);
    detail::for_pieces(x.dim(0), rows, [&](int64_t b, int64_t e) {
      Tensor xs = x.slice_rows(b, e), os = out.slice_rows(b, e);
      const uint32_t nr = detail::u32((e - b) * x.dim(1) * x.dim(2));
      if (pad) {  // (nr + 7) / 8 groups: checked above
        Tensor padded(dev, {int64_t(nr), int64_t(P4 * 4)});
        // The row itself [A, A + W4) copied, the rest [0, A) and [A + W4, P4) folded.
        auto pad_part = [&](const char* kernel, uint64_t j0, uint64_t n0, uint64_t j1, uint64_t n) {
          PadPush pp{uint32_t(W4), nr, int32_t(A), uint32_t(P4), uint32_t(border),
                     uint32_t(j0), uint32_t(n0), uint32_t(j1), uint32_t(n)};
          dev.stream().dispatch(dev.kernels().get(std::string("image_filters/") + kernel + tx), {src(xs), padded.span()}, pp,
                                {uint32_t((n + 7) / 8), (nr + 7) / 8, 1});
        };
        pad_part("pad_x_quads_plain", A, W4, 0, W4);
        pad_part("pad_x_quads", 0, A, A + W4, P4 - W4);
        const bool ptexel = texel && detail::texel_views_ok({padded.span()}, 16);
        XPush push{uint32_t(W4), nr, 0, int32_t(S), uint32_t(border), 0, uint32_t(blocks), uint32_t(P4)};
        const std::string kernel = std::string("image_filters/filter_x_quads") + (ubo_taps ? "_padded" : "") + (ptexel ? "_texel" : "");
        dev.stream().dispatch(dev.kernels().get(kernel),
                              {input_arg(padded, ptexel), k.span(), os.span()}, push,
                              {uint32_t(blocks + 7) / 8, (nr + 7) / 8, 1});
        return;
      }
      // Border blocks: groups of 1 block x 64 rows; interior: 8 blocks x 8 rows.
      auto border_cols = [&](uint64_t from, uint64_t to) {
        if (to <= from) return;
        const uint64_t b0 = from / kQuadBlock, b1 = (to + kQuadBlock - 1) / kQuadBlock;
        XPush push{uint32_t(W4), nr, int32_t(A), int32_t(S), uint32_t(border), uint32_t(b0), uint32_t(b1), uint32_t(W4)};
        dev.stream().dispatch(edge, {src(xs), k.span(), os.span()}, push, {uint32_t(b1 - b0), (nr + 63) / 64, 1});
      };
      border_cols(0, c0);
      if (in.hi > in.lo) {
        XPush push{uint32_t(W4), nr, int32_t(A), int32_t(S), uint32_t(border), uint32_t(in.lo), uint32_t(in.hi), uint32_t(W4)};
        dev.stream().dispatch(inner, {src(xs), k.span(), os.span()}, push,
                              {uint32_t(in.hi - in.lo + 7) / 8, (nr + 7) / 8, 1});
      }
      border_cols(c1, W4);
    });
  } else {
    const uint64_t S = (taps.size() + 3) / 4, tiles = (H + kQuadRows - 1) / kQuadRows;
    if (S > detail::kMaxLoopTrips || tiles > maxg[1] || planes > maxg[2]) return {};
    Tensor k = tap_quads(x, taps, 0);
    // Interior tiles: the first row read, t M - r, at least 0; the last, t M - r + M - 2 + 4 S, below H.
    const Split in = interior(int64_t(r), int64_t(H) + int64_t(r) + 1 - int64_t(kQuadRows) - 4 * int64_t(S), kQuadRows, tiles);
    // Central difference with texel inputs: its taps fixed (filter_y_quads.comp's -DCENTRAL).
    const bool central = texel && !detail::texel_round6_legacy() && taps == std::vector<float>{-0.5f, 0.0f, 0.5f};
    // ... and streamed, three rows live (filter_y_central.comp, no taps binding; the same bits).
    const bool streamed = central && !detail::mem13_legacy();
    const std::string variant = streamed ? "image_filters/filter_y_central_texel"
                                         : std::string("image_filters/filter_y_quads") + (central ? "_central" : "") + tx;
    gpu::Kernel& inner = dev.kernels().get(variant);
    gpu::Kernel& edge = dev.kernels().get(variant + "_border");
    detail::for_pieces(x.dim(0), rows, [&](int64_t b, int64_t e) {
      Tensor xs = x.slice_rows(b, e), os = out.slice_rows(b, e);
      const uint32_t np = detail::u32((e - b) * x.dim(1));
      auto go = [&](gpu::Kernel& kern, uint64_t t0, uint64_t t1) {
        if (t1 <= t0) return;
        YPush push{uint32_t(W4), uint32_t(H), np, int32_t(r), int32_t(S), uint32_t(border), uint32_t(t0), uint32_t(t1)};
        const gpu::Groups groups{uint32_t((W4 + 63) / 64), uint32_t(t1 - t0), np};
        if (streamed)
          dev.stream().dispatch(kern, {src(xs), os.span()}, push, groups);
        else
          dev.stream().dispatch(kern, {src(xs), k.span(), os.span()}, push, groups);
      };
      go(edge, 0, in.lo);
      go(inner, in.lo, in.hi);
      go(edge, in.hi, tiles);
    });
  }
  return out;
}

// A 1-D correlation: the vec4 kernels where they apply, else filter1d.comp.
Tensor forward1d(const Tensor& x, const std::vector<float>& taps, Axis axis, Border border, const char* op) {
  Tensor q = run_quads(x, taps, axis, border, op);
  return q.defined() ? q : run(x, taps, axis, border, false, op);
}

bool legacy_fused() {  // HEATNET_FUSED_LEGACY=1: separable filters as two vec4 passes (benchmarks)
  static const bool on = detail::env_switch("HEATNET_FUSED_LEGACY");
  return on;
}

// filter_fused.comp's -DWT and -DM: output vec4s along x and rows a lane (M: KY's multiple from
// 16 up). A y window of KY rows of 4 vec4s spills: 2 vec4s a lane when there is one.
uint64_t fused_block(uint64_t ky) { return ky > 1 ? 2 : 4; }
uint64_t fused_rows(uint64_t ky) { return (16 + ky - 1) / ky * ky; }

struct FusedPush {
  uint32_t W4, H, border, xb, edge, b0, b1, eb1, t0, t1;
  float kx[9], ky[9];
  uint32_t planes;
};

// kx along x, then ky along y in one pass (filter_fused.comp) for the tap counts it is built
// for, where the vec4 passes would apply and each border folds at most once; an undefined
// tensor otherwise. Each sum adds its taps in the order of the two passes.
Tensor run_fused(const Tensor& x, const std::vector<float>& kx, const std::vector<float>& ky, Border border,
                 const char* op) {
  if (legacy_filters() || legacy_fused() || x.rank() != 4 || x.dtype() != DType::F32 || x.dim(3) % 4 != 0 ||
      x.numel() == 0)
    return {};
  std::string variant = std::to_string(kx.size()) + "x" + std::to_string(ky.size());
  if (variant != "3x1" && variant != "3x3" && variant != "5x5") return {};
  // Fixed taps (Sobel, central difference x) skip the zero and unit products.
  const std::vector<float> deriv{-1, 0, 1}, smooth{1, 2, 1}, central{-0.5f, 0, 0.5f};
  if (kx == deriv && ky == smooth) variant = "sobel_x";
  if (kx == smooth && ky == deriv) variant = "sobel_y";
  if (kx == central && ky == std::vector<float>{1.0f}) variant = "central_x";
  if ((x.storage()->offset() + x.offset()) % 16 != 0) return {};
  gpu::Device& dev = detail::device_of(x);
  const uint64_t W = uint64_t(x.dim(3)), H = uint64_t(x.dim(2)), W4 = W / 4, rx = kx.size() / 2, ry = ky.size() / 2;
  if (border == Border::Reflect101 && ((W > 1 && rx > W - 1) || (H > 1 && ry > H - 1))) return {};
  const int64_t rows = detail::batch_rows(op, {&x});
  const uint64_t planes = uint64_t(std::min(rows, x.dim(0)) * x.dim(1));
  const uint64_t M = fused_rows(ky.size()), tiles = (H + M - 1) / M, WT = fused_block(ky.size()),
                 blocks = (W4 + WT - 1) / WT;
  const auto& maxg = dev.profile().max_workgroup_count;
  if (planes > maxg[2] || (blocks * tiles + 63) / 64 > maxg[0] || (2 * tiles + 63) / 64 > maxg[0]) return {};
  // Interior tiles read rows t M - ry .. t M + M - 1 + ry; interior blocks vec4s b WT - 1 .. b WT + WT.
  const Split ty = interior(int64_t(ry), int64_t(H) - int64_t(M + ry), int64_t(M), tiles);
  const Split bx = interior(1, int64_t(W4) - 1 - int64_t(WT), int64_t(WT), blocks);
  // The x border is only the first and last block when the interior blocks are all the rest.
  const bool split_x = bx.lo == 1 && bx.hi + 1 == blocks && blocks >= 3;
  const bool texel = texel_input(x, rows);
  const std::string tx = texel ? "_texel" : "";
  // The border row tiles of the interior blocks without the x fold (-DROWS), and the x fold
  // from two vec4 loads for the rest (-DXFOLD): the same bits.
  const bool split_edges = texel && !detail::mem9_legacy();
  // Two output vec4s a u64vec4 store (-DSTORE64W; pairs start at even vec4s: W4 and WT even).
  const bool wide = split_edges && !detail::mem14_legacy() && dev.profile().int64 && W4 % 2 == 0 && WT % 2 == 0;
  const std::string w = wide ? "_w" : "";
  gpu::Kernel& inner = dev.kernels().get("image_filters/filter_fused_" + variant + tx + w);
  gpu::Kernel& edge = dev.kernels().get("image_filters/filter_fused_" + variant + tx + "_border");
  gpu::Kernel& rows_edge =
      split_edges ? dev.kernels().get("image_filters/filter_fused_" + variant + tx + "_border_rows" + w) : edge;
  // ... whose edge lanes run over (side, tile, plane) flattened (-DEDGE_PLANES: groups busy).
  const bool edge_planes = split_edges && !detail::mem13_legacy() && (2 * tiles * planes + 63) / 64 <= maxg[0];
  gpu::Kernel& x_edge = split_edges ? dev.kernels().get("image_filters/filter_fused_" + variant + tx + "_border_x" +
                                                        (edge_planes ? "_planes" : ""))
                                    : edge;
  auto src = [&](const Tensor& t) { return input_arg(t, texel); };
  FusedPush push{};
  push.W4 = uint32_t(W4), push.H = uint32_t(H), push.border = uint32_t(border), push.eb1 = uint32_t(blocks - 1);
  std::copy(kx.begin(), kx.end(), push.kx);
  std::copy(ky.begin(), ky.end(), push.ky);
  Tensor out(dev, x.shape());
  detail::for_pieces(x.dim(0), rows, [&](int64_t b, int64_t e) {
    Tensor xs = x.slice_rows(b, e), os = out.slice_rows(b, e);
    const uint32_t np = detail::u32((e - b) * x.dim(1));
    auto go = [&](gpu::Kernel& k, bool xb, uint64_t b0, uint64_t b1, uint64_t t0, uint64_t t1) {
      if (b1 <= b0 || t1 <= t0) return;
      FusedPush p = push;
      p.xb = xb, p.edge = 0, p.b0 = uint32_t(b0), p.b1 = uint32_t(b1), p.t0 = uint32_t(t0), p.t1 = uint32_t(t1);
      dev.stream().dispatch(k, {src(xs), os.span()}, p, {uint32_t(((b1 - b0) * (t1 - t0) + 63) / 64), 1, np});
    };
    if (!split_x) {  // narrow images: every lane folds x
      go(x_edge, true, 0, blocks, 0, tiles);
      return;
    }
    go(inner, false, bx.lo, bx.hi, ty.lo, ty.hi);
    go(rows_edge, false, bx.lo, bx.hi, 0, ty.lo);
    go(rows_edge, false, bx.lo, bx.hi, ty.hi, tiles);
    // The first and last block of every tile, two lanes a tile.
    FusedPush p = push;
    p.xb = 1, p.edge = 1, p.t0 = 0, p.t1 = uint32_t(tiles), p.planes = np;
    if (edge_planes)
      dev.stream().dispatch(x_edge, {src(xs), os.span()}, p, {uint32_t((2 * tiles * uint64_t(np) + 63) / 64), 1, 1});
    else
      dev.stream().dispatch(x_edge, {src(xs), os.span()}, p, {uint32_t((2 * tiles + 63) / 64), 1, np});
  });
  return out;
}

// kx along x then ky along y: one fused pass where it applies, else two 1-D passes (one when
// ky is the identity {1}).
Tensor separable2d(const Tensor& x, const std::vector<float>& kx, const std::vector<float>& ky, Border border,
                   const char* op) {
  Tensor f = run_fused(x, kx, ky, border, op);
  if (f.defined()) return f;
  Tensor t = forward1d(x, kx, Axis::X, border, op);
  return ky.size() == 1 && ky[0] == 1.0f ? t : forward1d(t, ky, Axis::Y, border, op);
}

std::vector<float> to_float(const std::vector<double>& v) { return {v.begin(), v.end()}; }
Axis other(Axis a) { return a == Axis::X ? Axis::Y : Axis::X; }

const std::vector<float> kSobelDeriv{-1, 0, 1}, kSobelSmooth{1, 2, 1}, kCentral{-0.5f, 0, 0.5f};

}  // namespace

Tensor filter1d(const Tensor& x, const std::vector<float>& taps, Axis axis, Border border) {
  return forward1d(x, taps, axis, border, "filter1d");
}
Tensor filter1d_adjoint(const Tensor& g, const std::vector<float>& taps, Axis axis, Border border) {
  return run(g, taps, axis, border, true, "filter1d_adjoint");
}

std::vector<double> gaussian_kernel(int ksize, double sigma) {
  if (ksize <= 0 || ksize % 2 == 0) throw Error("gaussian_kernel: ksize must be odd and positive, got " + std::to_string(ksize));
  static const std::vector<double> fixed[4] = {
      {1.0},
      {0.25, 0.5, 0.25},
      {0.0625, 0.25, 0.375, 0.25, 0.0625},
      {0.03125, 0.109375, 0.21875, 0.28125, 0.21875, 0.109375, 0.03125}};
  if (sigma <= 0 && ksize <= 7) return fixed[ksize / 2];
  if (sigma <= 0) sigma = 0.3 * ((ksize - 1) * 0.5 - 1) + 0.8;
  std::vector<double> k(static_cast<size_t>(ksize));
  double scale = -0.5 / (sigma * sigma), total = 0;
  for (int i = 0; i < ksize; ++i) {
    double d = i - (ksize - 1) * 0.5;
    total += k[size_t(i)] = std::exp(scale * d * d);
  }
  for (double& v : k) v /= total;
  return k;
}

Tensor gaussian_blur(const Tensor& x, int ksize, double sigma, Border border) {
  auto k = to_float(gaussian_kernel(ksize, sigma));
  return separable2d(x, k, k, border, "gaussian_blur");
}
Tensor gaussian_blur_backward(const Tensor& g, int ksize, double sigma, Border border) {
  auto k = to_float(gaussian_kernel(ksize, sigma));
  return filter1d_adjoint(filter1d_adjoint(g, k, Axis::Y, border), k, Axis::X, border);
}

Tensor sobel(const Tensor& x, Axis axis, Border border) {
  // Fused: x first, then y; the two 1-D passes smooth first (their rounding differs slightly).
  Tensor f = axis == Axis::X ? run_fused(x, kSobelDeriv, kSobelSmooth, border, "sobel")
                             : run_fused(x, kSobelSmooth, kSobelDeriv, border, "sobel");
  if (f.defined()) return f;
  return forward1d(forward1d(x, kSobelSmooth, other(axis), border, "sobel"), kSobelDeriv, axis, border, "sobel");
}
Tensor sobel_backward(const Tensor& g, Axis axis, Border border) {
  return filter1d_adjoint(filter1d_adjoint(g, kSobelDeriv, axis, border), kSobelSmooth, other(axis), border);
}

Tensor central_difference(const Tensor& x, Axis axis, Border border) {
  return axis == Axis::X ? separable2d(x, kCentral, {1.0f}, border, "central_difference")
                         : forward1d(x, kCentral, axis, border, "central_difference");
}
Tensor central_difference_backward(const Tensor& g, Axis axis, Border border) {
  return filter1d_adjoint(g, kCentral, axis, border);
}

}  // namespace heatnet::ops
