// The fast CpuDevice (lavapipe) convolution: the source is first rewritten into the shifted
// pack (shaders/conv2d/tap_push.glsl), where every operand a tap needs is one aligned vec4,
// so the GEMM kernels (cpu_direct.comp, cpu_wgrad_x.comp) run with no bounds checks and
// no misaligned reads in their inner loops. The pack is skipped for 1x1 stride-1 layers
// whose input already has that layout.
#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>

#include "env_switch.hpp"
#include "ops/conv2d_internal.hpp"

namespace heatnet::ops::conv {

bool round7_legacy() {
  return detail::env_switch("HEATNET_CONV_ROUND7_LEGACY") || detail::env_switch("HEATNET_CONV_ROUND5_LEGACY");
}

namespace {

constexpr int64_t kLanes = 64;  // local_size_x of the kernels

// Register tiles (shaders.cmake lists the compiled ones). HEATNET_CONV_TILE="m32_n2" or
// HEATNET_WGRAD_TILE="k16_c8" override the choice, for tuning.
struct DirectTile {
  int64_t tm, tn;
};
bool round10_legacy();
DirectTile direct_tile(int64_t K, int64_t q4v, bool exact_c, bool one_tap) {
  if (const char* e = std::getenv("HEATNET_CONV_TILE")) {
    DirectTile t{};
    if (std::sscanf(e, "m%" SCNd64 "_n%" SCNd64, &t.tm, &t.tn) == 2) return t;
  }
  // cpu_direct_k_ (the stem): m16_n4 measured 1.25x faster than m32_n2 there.
  if (exact_c && K > 8 && q4v >= 4) return {16, 4};
  // The flat-tap kernel (3x3 and other taps): m16_n4 (the same count of accumulators, 16 x and
  // 16 weight vec4s a step instead of 8 and 32) measured 1.43-1.71x faster than m32_n2 in an hour
  // when the host ran m32_n2 at two thirds of its speed, at about m32_n2's earlier quiet-host
  // time (the same bits: a tile only picks which outputs a lane sums). HEATNET_CONV_TILE3_LEGACY=1
  // keeps m32_n2.
  if (!exact_c && !one_tap && K > 8 && q4v >= 4 && !round10_legacy() && !detail::env_switch("HEATNET_CONV_TILE3_LEGACY"))
    return {16, 4};
  return {K <= 8 ? 8 : K <= 16 ? 16 : 32, q4v >= 2 ? 2 : 1};
}
struct WgradTile {
  int64_t tk, tc;
};
// HEATNET_CONV_WTILE_LEGACY=1: the fifth round's grad-weight tiles.
bool wtile_legacy() { return round7_legacy() || detail::env_switch("HEATNET_CONV_WTILE_LEGACY"); }
WgradTile wgrad_tile(int64_t K, bool one_tap) {
  if (const char* e = std::getenv("HEATNET_WGRAD_TILE")) {
    WgradTile t{};
    if (std::sscanf(e, "k%" SCNd64 "_c%" SCNd64, &t.tk, &t.tc) == 2) return t;
  }
  // Fifth round: k16_c8 measured best of the four on the benchmark layers, k16_c16 1.01-1.13x
  // faster than it on the 1x1 ones (most at batch 1), k16_c4 1.15-1.35x slower everywhere.
  if (wtile_legacy()) {
    if (one_tap && K > 8) return {16, 16};
    return {K <= 8 ? 8 : 16, 8};
  }
  // Seventh round (with the 64-bit stores and the vec4 split sums): fewer gathers a product (a
  // lane's TK + TC operand vec4s a step for TK * TC sums): k32_c16 on 1x1, k16_c16 elsewhere.
  if (K <= 8) return {8, 8};
  if (one_tap && K > 16) return {32, 16};
  return {16, 16};
}

// The kernels below before their loops were flattened (nested tap / row loops, cpu_direct's
// channel-major step): HEATNET_CONV_TAPS_LEGACY=1, read on every call, for before/after
// benchmarks and the bit comparison test (the same adds in the same order: the same bits).
bool taps_legacy() { return detail::env_switch("HEATNET_CONV_TAPS_LEGACY"); }
// HEATNET_CONV_ROUND5_LEGACY=1 sets every switch below at once: the kernels as the fourth
// round left them, for whole-round before/after runs (bench conv --against).
bool round5_legacy() { return detail::env_switch("HEATNET_CONV_ROUND5_LEGACY"); }

// Forward with C % 4 != 0 (the 7x7 stem, C = 3; the thermal stem, C = 1) reduces over (c, r, s)
// as one run of 4-entry steps (cpu_direct_k_) instead of padding the channels to 4 (a quarter
// of the stem's FMAs, three quarters at C = 1, on zeros). HEATNET_CONV_FLATK_LEGACY=1 brings
// back the padded channels, for before/after runs and the bit comparison test.
bool flatk_legacy() { return round5_legacy() || detail::env_switch("HEATNET_CONV_FLATK_LEGACY"); }

// Grad-weight's columns walked by selects (cpu_wgrad_w*_, the same bits);
// HEATNET_CONV_WCOLS_LEGACY=1 brings back four divisions a column.
bool wcols_legacy() { return round5_legacy() || detail::env_switch("HEATNET_CONV_WCOLS_LEGACY"); }
// Grad-weight lanes over (channel block, column group) where that fills llvmpipe's vectors
// better (cpu_wgrad_l*_, the same bits); HEATNET_CONV_LANEK_LEGACY=1: channel blocks by workgroup.
bool lanek_legacy() { return round5_legacy() || detail::env_switch("HEATNET_CONV_LANEK_LEGACY"); }

// cpu_direct's accumulators stored as vec4s where Q % 4 == 0 (cpu_direct_v*_, the same
// values); HEATNET_CONV_VECOUT_LEGACY=1 brings back float stores.
bool vecout_legacy() { return round5_legacy() || detail::env_switch("HEATNET_CONV_VECOUT_LEGACY"); }

// The shifted pack read by vec4s (pack_shift_vec, the same values);
// HEATNET_CONV_VPACK_LEGACY=1 brings back pack_shift_grid's scalar loads.
bool vpack_legacy() { return round5_legacy() || detail::env_switch("HEATNET_CONV_VPACK_LEGACY"); }
// 1x1 weights read where they lie (cpu_direct_ra_ / rd_, the same bits);
// HEATNET_CONV_RAWW_LEGACY=1 brings back the pack_taps_1x1 pass.
bool raww_legacy() { return round5_legacy() || detail::env_switch("HEATNET_CONV_RAWW_LEGACY"); }

// Grad-weight's and pack_shift_vec's vec4 stores made as two 64-bit halves (cpu_wgrad_*v64,
// pack_shift_vec*_64: the same values); HEATNET_CONV_STORE64_LEGACY=1 brings back vec4 stores.
bool store64_legacy() { return round7_legacy() || detail::env_switch("HEATNET_CONV_STORE64_LEGACY"); }

// How many workgroups grad-weight's row splits aim for: 32, enough for every core and a few more
// for balance, whatever the device's threads, so that the order of the adds (and the bits) does
// not follow LP_NUM_THREADS. HEATNET_WGRAD_GROUPS=n sets n (tuning, tests). A rule sized to the
// threads (4 a thread, none on one) measured 1.04-1.18x on the short batch-1 passes, but its
// other bits at two threads turned the tiny demo's HeatNet night result below the RGB
// teacher's, and made results differ across thread counts: dropped (ARCHITECTURE, eighth round).
// HEATNET_CONV_ROUND8_LEGACY=1 (or the seventh round's switch) keeps the stem's 7-copy pack
// (ROWTAPS at rowtaps_grad_weight), for before/after runs.
bool round8_legacy() { return round7_legacy() || detail::env_switch("HEATNET_CONV_ROUND8_LEGACY"); }
// HEATNET_CONV_ROUND9_LEGACY=1 (or an earlier round's switch) sets both switches of the ninth
// round (QPACK, ROWTAPS3: the 3x3 weight pack and grad-weight), for whole-round before/after runs.
bool round9_legacy() { return round8_legacy() || detail::env_switch("HEATNET_CONV_ROUND9_LEGACY"); }
// HEATNET_CONV_ROUND10_LEGACY=1 (or an earlier round's switch) sets every switch of the tenth
// round (BLOCKS_X, PACK_HALVES: cpu_direct's channel blocks along x and a single image's pack by
// halves of its rows; TILE3, ROWTAPS_K16: the 3x3 and stem tiles; WSHORT, DSHORT: the 1x1 loops
// turned round), for whole-round before/after runs.
bool round10_legacy() { return round9_legacy() || detail::env_switch("HEATNET_CONV_ROUND10_LEGACY"); }
int64_t wgrad_groups_wanted() {
  if (const char* e = std::getenv("HEATNET_WGRAD_GROUPS")) return std::max<int64_t>(1, std::atoll(e));
  return 32;
}
// Row splits (at least 8 rows each) for `groups` workgroups a split over `rows` (n, p) rows.
int64_t wgrad_splits(int64_t groups, int64_t rows) {
  return std::clamp<int64_t>(ceil_div(wgrad_groups_wanted(), groups), 1, std::max<int64_t>(1, rows / 8));
}

// cpu_wgrad_short's compiled slice lengths (column-vec4 pairs) and their tiles (shaders.cmake;
// {0, 0}: none); HEATNET_WSHORT_TILE="k32_c16" picks another compiled one, for tuning. On 1x1
// 2048->2048 @8x8 b1 (8 steps), against k128_c16: k32_c16 0.87-0.88x, k64_c16 0.94x, k256_c16
// 1.00-1.03x (a lane's x operands, gathered once, serve more channels; 32 workgroups stay
// enough for the threads). Not taken: 32 steps (1x1 512->128 @32x32 b1, 2048->2048 @8x8 b4;
// k128_c8) measured 1.02-1.52x in most launches but 0.71-0.93x in 4 of 25 (2 of 3 whole bench
// runs: the new kernel alone slow in those processes, 80-83 against 52 ms); 64 steps (512->128
// b4) 0.96-1.04x.
struct ShortTile {
  int64_t tk, tc;
};
ShortTile short_tile(int64_t steps) {
  if (steps != 8) return {0, 0};
  if (const char* e = std::getenv("HEATNET_WSHORT_TILE")) {
    ShortTile t{};
    if (std::sscanf(e, "k%" SCNd64 "_c%" SCNd64, &t.tk, &t.tc) == 2) return t;
  }
  return {128, 16};
}

// cpu_direct_short's compiled reduction length (source channels) and output channels a
// workgroup (shaders.cmake lists the tiles; column vec4s a lane: 8, or fewer on short rows).
constexpr int64_t kShortC = 128, kShortTM = 128;

int64_t round4(int64_t v) { return (v + 3) / 4 * 4; }

// A convolution as the kernels see it (tap_push.glsl): source C x H x W, output K x P x Q.
struct Problem {
  int64_t N, C, H, W, K, P, Q, R, S;
  int sh, sw, dh, dw, ph, pw;
  // The pack keeps C channels, not C rounded up to 4: the flat-K forward (cpu_direct_k_) and
  // grad-weight, whose columns never read the padding channels.
  bool exact_c = false;
  int64_t Cp() const { return exact_c ? C : round4(C); }
  int64_t CRS4() const { return round4(C * R * S); }
  int64_t Q4v() const { return (Q + 3) / 4; }
  int64_t Hp() const { return (P - 1) * sh + (R - 1) * dh + 1; }
  int64_t pack_per_image() const { return S * Cp() * Hp() * Q4v() * 4; }
  // The source already is its own pack: 1x1, stride 1, no padding, aligned rows.
  bool identity() const { return R == 1 && S == 1 && sh == 1 && sw == 1 && ph == 0 && pw == 0 && C % 4 == 0 && W % 4 == 0; }
  TapPush push() const {
    TapPush t{};
    t.C = u32(C), t.Cp = u32(Cp()), t.H = u32(H), t.W = u32(W), t.Hp = u32(Hp());
    t.K = u32(K), t.P = u32(P), t.Q = u32(Q), t.Q4v = u32(Q4v()), t.R = u32(R), t.S = u32(S);
    t.sh = sh, t.sw = sw, t.dh = dh, t.dw = dw, t.ph = ph, t.pw = pw;
    return t;
  }
};

Problem forward_problem(const Geometry& g) {
  return {g.N, g.C, g.H, g.W, g.K, g.P, g.Q, g.R, g.S,
          g.p.stride_h, g.p.stride_w, g.p.dilation_h, g.p.dilation_w, g.p.pad_h, g.p.pad_w};
}

// Whether one image's pack fits a binding and one invocation's loops stay in the limit.
bool usable(const gpu::Device& dev, const Problem& pr, int64_t loop_trips) {
  if (loop_trips > kMaxLoopTrips) return false;
  int64_t biggest = std::max({pr.pack_per_image(), pr.C * pr.H * pr.W, pr.K * pr.P * pr.Q});
  return biggest <= binding_elements(dev.profile());
}

// The pack of images [n0, n0 + nb) of src, or src itself where it already is one.
struct Packed {
  Tensor keep;  // the pack, when one was made
  Bound b;
};
// row_halves: where pack_shift_taps makes the pack, its workgroups image-major and then by halves
// of the rows (_rh, the same values), the order of cpu_direct's cells with channel blocks along x.
Packed pack_shift(const Problem& pr, const Tensor& src, int64_t n0, int64_t nb, bool row_halves = false) {
  gpu::Device& dev = src.storage()->device();
  const int64_t img = pr.C * pr.H * pr.W;
  Bound sb = bind(src, n0 * img, nb * img);
  if (pr.identity() && sb.off % 4 == 0) return {Tensor(), sb};
  Packed out;
  out.keep = Tensor(dev, {nb * pr.pack_per_image()});
  out.b = bind(out.keep);
  TapPush push = pr.push();
  push.N = u32(nb), push.off0 = sb.off;
  const int64_t planes = nb * pr.Cp() * pr.S;
  // pack_shift_grid: no per-lane division (the same values); the pack starts its binding.
  if (!taps_legacy() && out.b.off == 0 && planes <= 65535 && pr.Hp() <= 8 * kMaxLoopTrips) {
    // pack_shift_vec: vec4 loads where the source rows are whole vec4s (the same values).
    const bool vec = !vpack_legacy() && pr.W % 4 == 0 && sb.off % 4 == 0 && (pr.sw == 1 || pr.sw == 2);
    // ... stored as 64-bit halves where the device has shaderInt64 (the same values).
    const char* s64 = dev.profile().int64 && !store64_legacy() ? "_64" : "";
    // pack_shift_taps: all S copies of a row a lane from one set of loads, for the (SW, S, DW,
    // PW) compiled (shaders.cmake); HEATNET_CONV_TAPPACK_LEGACY=1 brings back pack_shift_vec.
    struct TapPack {
      int sw, S, dw, pw;
    };
    constexpr TapPack kTapPacks[] = {{1, 3, 1, 1}, {1, 3, 2, 2}, {2, 7, 1, 3}};
    const bool taps = vec && *s64 && !detail::env_switch("HEATNET_CONV_TAPPACK_LEGACY") &&
                      std::any_of(std::begin(kTapPacks), std::end(kTapPacks), [&](const TapPack& t) {
                        return t.sw == pr.sw && t.S == pr.S && t.dw == pr.dw && t.pw == pr.pw;
                      });
    if (taps) {
      gpu::Kernel& k = dev.kernels().get("conv2d/pack_shift_taps_w" + std::to_string(pr.sw) + "_s" +
                                         std::to_string(pr.S) + "_d" + std::to_string(pr.dw) + "_p" +
                                         std::to_string(pr.pw) + "_64" + (row_halves ? "_rh" : ""));
      const gpu::Groups groups = row_halves ? gpu::Groups{ceil_div(pr.Q4v(), 8), ceil_div(pr.Cp(), 2), u32(2 * nb)}
                                            : gpu::Groups{ceil_div(pr.Q4v(), 8), 1, u32(nb * pr.Cp())};
      dev.stream().dispatch(k, {gpu::texel(sb.span, VK_FORMAT_R32G32B32A32_SFLOAT), out.b.span}, push, groups);
      return out;
    }
    gpu::Kernel& k = dev.kernels().get(vec ? std::string(pr.sw == 1 ? "conv2d/pack_shift_vec1" : "conv2d/pack_shift_vec2") + s64
                                           : std::string("conv2d/pack_shift_grid"));
    dev.stream().dispatch(k, {gpu::texel(sb.span, vec ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R32_SFLOAT), out.b.span},
                          push, {ceil_div(pr.Q4v(), 8), 1, u32(planes)});
  } else {
    gpu::Kernel& k = dev.kernels().get("conv2d/pack_shift");
    dev.stream().dispatch(k, {gpu::texel(sb.span, VK_FORMAT_R32_SFLOAT), out.b.span}, push,
                          dev.stream().groups_for(k, uint64_t(out.keep.numel() / 4)));
  }
  return out;
}

// pack_taps.comp: blocks of `tm` output channels, each rows (source channel, tap) + bias.
Tensor pack_taps(const Geometry& g, const Problem& pr, const Tensor& w, const Tensor* bias, bool dgrad, int64_t tm) {
  gpu::Device& dev = w.storage()->device();
  const int64_t blocks = (pr.K + tm - 1) / tm;
  Tensor packed(dev, {blocks * ((pr.exact_c ? pr.CRS4() : pr.R * pr.S * pr.Cp()) + 1) * tm});
  Bound wb = bind(w), bb = bias ? bind(*bias) : wb, pb = bind(packed);
  TapPush push{};
  push.C = u32(g.C), push.K = u32(g.K), push.R = u32(g.R), push.S = u32(g.S), push.Cp = u32(pr.Cp());
  push.cols = u32(tm / 4), push.off0 = wb.off, push.off1 = bb.off, push.off2 = pb.off;
  push.flags = (bias ? 1u : 0u) | (dgrad ? 2u : 0u);
  // pack_taps_grid: a source channel a lane, no per-lane division; pack_taps_1x1: vec4 loads
  // where the channel counts allow (both the same values as pack_taps).
  if (pr.exact_c) {
    // The weights w[k][c][r][s] read as 1 x 1 of C*R*S channels: rows in (c, r, s) order.
    push.C = u32(g.crs()), push.R = 1, push.S = 1, push.Cp = u32(pr.CRS4());
    gpu::Kernel& k = dev.kernels().get("conv2d/pack_taps_grid");
    dev.stream().dispatch(k, {gpu::texel(wb.span, VK_FORMAT_R32_SFLOAT), bb.span, pb.span}, push,
                          {ceil_div(pr.CRS4(), kLanes), 2, u32(blocks)});
    return packed;
  }
  const bool vec1x1 = g.R == 1 && g.S == 1 && g.C % 4 == 0 && g.K % 4 == 0 && wb.off % 4 == 0;
  // pack_taps_quad: 3x3 with channel counts % 4 == 0, a lane 4 x 4 channels from vec4 loads, 64-bit
  // stores (the same values as pack_taps_grid); HEATNET_CONV_QPACK_LEGACY=1 keeps pack_taps_grid.
  const bool quad = !taps_legacy() && !round9_legacy() && !detail::env_switch("HEATNET_CONV_QPACK_LEGACY") &&
                    g.R * g.S == 9 && g.C % 4 == 0 && g.K % 4 == 0 && wb.off % 4 == 0 && pb.off % 4 == 0 &&
                    dev.profile().int64 && blocks * tm / 4 <= 65535;
  if (quad) {
    gpu::Kernel& k = dev.kernels().get(dgrad ? "conv2d/pack_taps_quad_rs9_dgrad" : "conv2d/pack_taps_quad_rs9");
    dev.stream().dispatch(k, {gpu::texel(wb.span, VK_FORMAT_R32G32B32A32_SFLOAT), bb.span, pb.span}, push,
                          {ceil_div(pr.Cp() / 4, kLanes), u32(blocks * tm / 4), 1});
  } else if (!taps_legacy() && vec1x1 && pb.off % 4 == 0 && blocks <= 65535) {
    gpu::Kernel& k = dev.kernels().get("conv2d/pack_taps_1x1");
    dev.stream().dispatch(k, {gpu::texel(wb.span, VK_FORMAT_R32G32B32A32_SFLOAT), bb.span, pb.span}, push,
                          {ceil_div(pr.Cp() / 4, kLanes), 2, u32(blocks)});
  } else if (!taps_legacy() && pb.off % 4 == 0 && blocks <= 65535) {
    gpu::Kernel& k = dev.kernels().get("conv2d/pack_taps_grid");
    dev.stream().dispatch(k, {gpu::texel(wb.span, VK_FORMAT_R32_SFLOAT), bb.span, pb.span}, push,
                          {ceil_div(pr.Cp(), kLanes), u32(pr.R * pr.S + 1), u32(blocks)});
  } else {
    gpu::Kernel& k = dev.kernels().get("conv2d/pack_taps");
    dev.stream().dispatch(k, {wb.span, bb.span, pb.span}, push, dev.stream().groups_for(k, uint64_t(packed.numel())));
  }
  return packed;
}

// 1x1 w (K x C, channel counts % 4 == 0) as C rows of K, for cpu_direct_short's grad-input:
// pack_taps_1x1's forward layout with the roles of K and C swapped, one block (plus its zero bias row).
Tensor weights_by_output_1x1(const Geometry& g, const Tensor& w) {
  gpu::Device& dev = w.storage()->device();
  Tensor packed(dev, {(g.C + 1) * g.K});
  Bound wb = bind(w), pb = bind(packed);
  TapPush push{};
  push.C = u32(g.C), push.K = u32(g.K), push.R = 1, push.S = 1, push.Cp = u32(g.C);
  push.cols = u32(g.K / 4), push.off0 = wb.off, push.off1 = 0, push.off2 = pb.off, push.flags = 0;
  gpu::Kernel& k = dev.kernels().get("conv2d/pack_taps_1x1");
  dev.stream().dispatch(k, {gpu::texel(wb.span, VK_FORMAT_R32G32B32A32_SFLOAT), wb.span, pb.span}, push,
                        {ceil_div(g.C / 4, kLanes), 2, 1});
  return packed;
}

// out = conv(src, packed weights) as `pr` describes; out is N x K x P x Q.
bool direct(const Geometry& g, Problem pr, const Tensor& src, const Tensor& w, const Tensor* bias,
            const Tensor& out, bool dgrad) {
  gpu::Device& dev = src.storage()->device();
  pr.exact_c = !dgrad && pr.C % 4 != 0 && pr.R * pr.S > 1 && !taps_legacy() && !flatk_legacy();
  if (!usable(dev, pr, pr.exact_c ? pr.CRS4() / 4 : (pr.Cp() / 4) * (pr.R * pr.S + pr.R + 1))) return false;
  DirectTile tile = direct_tile(pr.K, pr.Q4v(), pr.exact_c, pr.R == 1 && pr.S == 1);
  int64_t cells = pr.P * ((pr.Q4v() + tile.tn - 1) / tile.tn);
  const int64_t out_img = pr.K * pr.P * pr.Q;
  // Few output pixels and a long reduction (1x1 2048->2048 at 8x8, one image): the older
  // cpu_tile measured 1.6x faster there with the legacy weight pack; with pack_taps_grid
  // cpu_direct is 1.6-1.9x faster than cpu_tile, so only the legacy kernels keep the rule.
  if (taps_legacy() && pr.N * cells < 32 && pr.C * pr.R * pr.S >= 1024) return false;
  const bool one_tap = pr.R == 1 && pr.S == 1;
  // 1x1 with channel counts % 4 == 0 and at most two 8-lane vectors of output cells (so each
  // packed weight would be read at most twice): the kernel reads w where it lies (RAW_W), no
  // pack pass. 1x1 2048->2048 at 8x8, batch 1: 1.13-1.22x; with more cells the pack's
  // sequential order pays (raw measured 0.5-0.9x at 512->128 @32x32 and at batch 4).
  const bool raw = !taps_legacy() && !raww_legacy() && one_tap && pr.N * cells <= 16 && pr.C % 4 == 0 &&
                   pr.K % 4 == 0 && bind(w).off % 4 == 0;
  // RAW_W with 16 output channels a lane, not 32 (the cells, tn, stay): measured 1.23-1.32x
  // (forward) and 1.12-1.17x (grad-input) at 1x1 2048->2048 @8x8, batch 1;
  // HEATNET_CONV_RAWTILE_LEGACY=1 keeps 32.
  if (raw && tile.tm == 32 && !std::getenv("HEATNET_CONV_TILE") && !round7_legacy() &&
      !detail::env_switch("HEATNET_CONV_RAWTILE_LEGACY"))
    tile.tm = 16;
  // 1x1 grad-input whose reduction is exactly kShortC channels (1x1 512->128), not RAW_W:
  // cpu_direct_short over w^T, the loop turned round (the same bits), kShortTM output channels a
  // workgroup unless HEATNET_CONV_TILE says; HEATNET_CONV_DSHORT_LEGACY=1 keeps cpu_direct_va_1x1.
  const bool short_c = dgrad && one_tap && !raw && !taps_legacy() && !vecout_legacy() && pr.C == kShortC &&
                       pr.K % 4 == 0 && pr.Q % 4 == 0 && bind(out).off % 4 == 0 && bind(w).off % 4 == 0 &&
                       !round10_legacy() && !detail::env_switch("HEATNET_CONV_DSHORT_LEGACY");
  if (short_c && !std::getenv("HEATNET_CONV_TILE")) {
    tile = {kShortTM, pr.Q4v() >= 8 ? 8 : pr.Q4v() >= 4 ? 4 : pr.Q4v() >= 2 ? 2 : 1};
    cells = pr.P * ((pr.Q4v() + tile.tn - 1) / tile.tn);
  }
  Tensor wp = raw ? Tensor() : short_c ? weights_by_output_1x1(g, w) : pack_taps(g, pr, w, bias, dgrad, tile.tm);
  // vec4 stores: whole rows of 4-aligned columns in every chunk's binding. Measured 1.06-1.7x
  // faster on the 1x1 and flat-K kernels, 0.7-0.9x on the flat-tap (3x3) kernel, which keeps
  // float stores.
  const bool vec_out = !taps_legacy() && !vecout_legacy() && (one_tap || pr.exact_c) && pr.Q % 4 == 0 &&
                       bind(out).off % 4 == 0;
  gpu::Kernel& k =
      short_c ? dev.kernels().get("conv2d/cpu_direct_short_m" + std::to_string(tile.tm) + "_n" + std::to_string(tile.tn) +
                                  "_c" + std::to_string(kShortC)) :
      dev.kernels().get(std::string("conv2d/cpu_direct_") +
                        (vec_out ? "v" : "") +
                        (taps_legacy() ? "" : pr.exact_c ? "k_" : raw ? (dgrad ? "rd_" : "ra_") : one_tap ? "a_" : "f_") +
                        (one_tap ? "1x1_" : "") + "m" +
                        std::to_string(tile.tm) + "_n" + std::to_string(tile.tn));
  const int64_t biggest = std::max({pr.pack_per_image(), pr.C * pr.H * pr.W, out_img});
  const int64_t chunk = batch_chunk(dev.profile(), pr.N, biggest, (cells + kLanes - 1) / kLanes + 1);
  Bound wb = bind(raw ? w : wp), bb = raw && bias ? bind(*bias) : wb;
  for (int64_t n0 = 0; n0 < pr.N; n0 += chunk) {
    const int64_t nb = std::min(chunk, pr.N - n0);
    // Which operand each of llvmpipe's threads keeps to itself. llvmpipe hands each thread one
    // contiguous run of a dispatch's workgroups, mostly the same thread the same run dispatch
    // after dispatch, and a buffer rewritten every call (a pack) that the other core has read
    // costs a cross-core invalidation a line. With channel blocks along y (the older order) a
    // thread reads all of the source pack and its own channel blocks of the weight pack, whose
    // pass splits the same way; with channel blocks along x (flags & 4, the same bits) a thread
    // reads its own images (or rows) of the source, as the pack pass and the layers before it
    // split, and all of the weights. So the larger of the two is the one kept apart.
    const uint32_t cell_groups = ceil_div(nb * cells, kLanes), blocks = ceil_div(pr.K, tile.tm);
    // (pack_per_image is C*H*W where the source is its own pack)
    const int64_t source_elems = nb * pr.pack_per_image(), weight_elems = raw ? 0 : wp.numel();
    const bool blocks_x = !round10_legacy() && !detail::env_switch("HEATNET_CONV_BLOCKS_X_LEGACY") &&
                          cell_groups <= 65535 && source_elems >= weight_elems;
    // ... and, for one image (several already split by image), the source pack made by halves of
    // its rows: six launch pairs at two threads on two L3s read the stem's b1 forward 1.09x, the
    // 3x3 b1 rows 0.98-1.04x and the b4 rows (not needing it) 0.96-0.98x.
    // HEATNET_CONV_PACK_HALVES_LEGACY=1: by planes.
    const bool halves = blocks_x && nb == 1 && !detail::env_switch("HEATNET_CONV_PACK_HALVES_LEGACY");
    Packed xs = pack_shift(pr, src, n0, nb, halves);
    Bound ob = bind(out, n0 * out_img, nb * out_img);
    TapPush push = pr.push();
    push.N = u32(nb), push.off0 = xs.b.off, push.off1 = wb.off, push.off2 = ob.off, push.cols = u32(tile.tm / 4);
    const gpu::Arg xt = gpu::texel(xs.b.span, VK_FORMAT_R32G32B32A32_SFLOAT);
    const gpu::Arg wt = gpu::texel(wb.span, VK_FORMAT_R32G32B32A32_SFLOAT);
    const gpu::Groups groups = blocks_x ? gpu::Groups{blocks, cell_groups, 1} : gpu::Groups{cell_groups, blocks, 1};
    push.flags = blocks_x ? 4u : 0u;
    if (raw) {
      push.flags |= bias ? 1u : 0u, push.split_rows = bb.off;  // RAW_W: the bias's offset
      dev.stream().dispatch(k, {xt, wt, ob.span, bb.span}, push, groups);
    } else {
      dev.stream().dispatch(k, {xt, wt, ob.span}, push, groups);
    }
  }
  return true;
}

// Grad-weight for the compiled (sw, S, dw, pw) (the 7x7/2 stem; 3x3 at stride 1, padding 1 or
// dilation 2 padding 2): cpu_wgrad_rowtaps reads one padded copy of x, S = 1 in the pack's terms,
// instead of the S shifted copies, and a lane owns whole (c, r) rows of taps, whose tap vec4s share
// their raw vec4s (a step's 14 tap vec4s from 6 gathers on the stem, 6 from 4 at 3x3). The same
// products in the same order as cpu_wgrad_lwd* / wd*, so with the same splits the same bits: the
// 3x3 ones take the batch chunk and split count of the per-tap kernel they replace (`chunk`,
// `splits`), the stem its own (as measured in the eighth round). HEATNET_CONV_ROWTAPS_LEGACY=1
// brings back the S-copy pack for all, HEATNET_CONV_ROWTAPS3_LEGACY=1 for the 3x3 ones.
// A lane's output channels: 8 (tenth round) measured 1.20-1.36x faster than 16 on the stem and
// 1.05-1.10x on the 3x3 layers (one thread, the host slowing the larger tile; half of a lane's
// sums on the stack), the same bits (a tile only picks which sums a lane makes, and the splits
// stay: one workgroup of lanes a split either way on the stem). HEATNET_CONV_ROWTAPS_K16_LEGACY=1
// keeps 16.
int64_t rowtaps_tk() {
  return round10_legacy() || detail::env_switch("HEATNET_CONV_ROWTAPS_K16_LEGACY") ? 16 : 8;
}
struct RowTaps {
  int sw, S, dw, pw;
  int64_t tp;  // (c, r) rows a lane
};
constexpr RowTaps kRowTaps[] = {{2, 7, 1, 3, 3}, {1, 3, 1, 1, 5}, {1, 3, 2, 2, 5}};
bool rowtaps_grad_weight(const Geometry& g, const Problem& pr, const Tensor& dy, const Tensor& x, const Tensor& dw,
                         int64_t chunk, int64_t splits) {
  const int64_t q4 = pr.Q4v();
  if (taps_legacy() || wcols_legacy() || lanek_legacy() || round8_legacy() || detail::env_switch("HEATNET_CONV_ROWTAPS_LEGACY") ||
      !pr.exact_c || q4 % 2 != 0)
    return false;
  const RowTaps* rt = nullptr;
  for (const RowTaps& t : kRowTaps)
    if (t.sw == pr.sw && t.S == pr.S && t.dw == pr.dw && t.pw == pr.pw) rt = &t;
  const bool stem = rt && rt->sw == 2;
  if (!rt || (!stem && (round9_legacy() || detail::env_switch("HEATNET_CONV_ROWTAPS3_LEGACY")))) return false;
  gpu::Device& dev = dy.storage()->device();
  // The padded copy: unit column stride, pw rounded up to 4 columns of left padding, rows of
  // sw * (Q4v - 2) + RAW vec4s (the last step reads raw vec4s from sw * (Q4v - 2); RAW as the shader).
  const int64_t lpad = (pr.pw + 3) / 4 * 4, raw = (7 * pr.sw + (pr.S - 1) * pr.dw + lpad - pr.pw) / 4 + 1;
  Problem pk = pr;
  pk.S = 1, pk.sw = 1, pk.dw = 1, pk.pw = int(lpad), pk.Q = 4 * (pr.sw * (q4 - 2) + raw);
  const int64_t rows_max = kMaxLoopTrips / (q4 + 2);
  if (rows_max < 1 || !usable(dev, pk, 0)) return false;
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  if (stem) chunk = batch_chunk(dev.profile(), g.N, std::max({xi, yi, pk.pack_per_image()}), 1);
  const int64_t tk = rowtaps_tk(), tp = rt->tp;
  const int64_t lanes = ceil_div(g.C * g.R, tp) * ceil_div(g.K, tk);
  const uint32_t gx = ceil_div(lanes, kLanes);
  const int64_t rows = std::min(chunk, g.N) * g.P;
  if (stem) splits = wgrad_splits(gx, rows);
  gpu::Kernel& k = dev.kernels().get("conv2d/cpu_wgrad_rowtaps_w" + std::to_string(rt->sw) + "_s" + std::to_string(rt->S) +
                                     "_d" + std::to_string(rt->dw) + "_p" + std::to_string(rt->pw) + "_k" +
                                     std::to_string(tk) + "_t" + std::to_string(tp));
  split_k_rows(dw, 0, g.N, chunk, splits, (rows + rows_max - 1) / rows_max,
               [&](int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t sp, bool) {
                 Packed xs = pack_shift(pk, x, n0, nb);
                 Bound yb = bind(dy, n0 * yi, nb * yi);
                 TapPush push = pr.push();
                 push.N = u32(nb), push.off0 = yb.off, push.off1 = xs.b.off, push.off2 = out_off;
                 push.split_rows = ceil_div(nb * g.P, sp), push.cols = u32(pk.Q4v());
                 dev.stream().dispatch(k,
                                       {gpu::texel(yb.span, VK_FORMAT_R32G32B32A32_SFLOAT),
                                        gpu::texel(xs.b.span, VK_FORMAT_R32G32B32A32_SFLOAT), part.span},
                                       push, {gx, 1, sp});
               });
  return true;
}

}  // namespace

bool taps_forward(const Geometry& g, const Tensor& x, const Tensor& w, const Tensor* bias, const Tensor& y) {
  return direct(g, forward_problem(g), x, w, bias, y, false);
}

// At stride 1, grad-input is the forward convolution of dy with the weights transposed
// (source k, output c), taps flipped, and padding dilation*(taps-1) - pad (may be < 0).
bool taps_grad_input(const Geometry& g, const Tensor& dy, const Tensor& w, const Tensor& dx) {
  if (g.p.stride_h != 1 || g.p.stride_w != 1) return false;
  const int dh = g.p.dilation_h, dw = g.p.dilation_w;
  Problem pr{g.N, g.K, g.P, g.Q, g.C, g.H, g.W, g.R, g.S, 1, 1, dh, dw,
             dh * int(g.R - 1) - g.p.pad_h, dw * int(g.S - 1) - g.p.pad_w};
  return direct(g, pr, dy, w, nullptr, dx, true);
}

bool taps_grad_weight(const Geometry& g, const Tensor& dy, const Tensor& x, const Tensor& dw) {
  gpu::Device& dev = dy.storage()->device();
  Problem pr = forward_problem(g);
  pr.exact_c = !taps_legacy() && !flatk_legacy();
  // dy is read as vec4s along q: whole, aligned rows.
  if (g.Q % 4 != 0 || bind(dy).off % 4 != 0) return false;
  const int64_t q4 = g.Q / 4;
  const int64_t rows_max = kMaxLoopTrips / (q4 + 2);
  if (rows_max < 1 || !usable(dev, pr, 0)) return false;
  const int64_t xi = g.C * g.H * g.W, yi = g.K * g.P * g.Q;
  const int64_t chunk = batch_chunk(dev.profile(), g.N, std::max({xi, yi, pr.pack_per_image()}), 1);
  const WgradTile tile = wgrad_tile(g.K, g.R == 1 && g.S == 1 && !round5_legacy());
  // cpu_wgrad_d (even Q4v): two column vec4s a trip and one float sum a column, which changes
  // the order of the adds; cpu_wgrad_f keeps the legacy kernel's order and bits.
  const char* kind = taps_legacy()    ? "x"
                     : wcols_legacy() ? (q4 % 2 == 0 ? "d" : "f")
                                      : (q4 % 2 == 0 ? "wd" : "wf");
  const std::string tname = "_k" + std::to_string(tile.tk) + "_c" + std::to_string(tile.tc);
  // llvmpipe runs a workgroup as 8-lane vectors: with lanes over (channel block, column group)
  // together (l*), fewer vectors where the column groups fill them badly (the stem: 12 -> 10).
  const int64_t cgroups = ceil_div(g.crs(), tile.tc), kblocks = ceil_div(g.K, tile.tk);
  const int64_t vec_now = kblocks * (cgroups / kLanes * (kLanes / 8) + ceil_div(cgroups % kLanes, 8));
  const bool lane_k = !taps_legacy() && !wcols_legacy() && !lanek_legacy() &&
                      ceil_div(cgroups * kblocks, 8) * 20 < vec_now * 19;
  const std::string pre = std::string("conv2d/cpu_wgrad_") + (lane_k ? "l" : "") + kind;
  gpu::Kernel& k = dev.kernels().get(pre + tname);
  // vec4 stores of the sums (measured 1.0-1.2x): whole vec4s of columns, aligned slices.
  const bool vec_part = !taps_legacy() && !wcols_legacy() && !vecout_legacy() && g.crs() % 4 == 0 && tile.tc % 4 == 0;
  // ... as 64-bit pairs (u64vec2) where the device has shaderInt64 (the same values).
  const bool store64 = vec_part && dev.profile().int64 && !store64_legacy();
  gpu::Kernel* kv = vec_part ? &dev.kernels().get(pre + (store64 ? "v64" : "v") + tname) : nullptr;
  // ... 8 columns a store where C*R*S % 8 == 0 (cpu_wgrad_*v64w, the same values);
  // HEATNET_CONV_WIDE8_LEGACY=1 keeps 4.
  const bool wide8 = store64 && g.crs() % 8 == 0 && tile.tc % 8 == 0 && !detail::env_switch("HEATNET_CONV_WIDE8_LEGACY");
  gpu::Kernel* kw = wide8 ? &dev.kernels().get(pre + "v64w" + tname) : nullptr;
  // Columns that are not whole vec4s (the stem: C*R*S = 147) and split partials: each slice
  // written [column][k] as 64-bit pairs of whole vec4s of k (cpu_wgrad_*t64), reduce_splits_t
  // writing dw back; HEATNET_CONV_PART_T_LEGACY=1 brings back the float stores.
  const bool part_t = !vec_part && !taps_legacy() && !wcols_legacy() && dev.profile().int64 && !store64_legacy() &&
                      g.K % 4 == 0 && tile.tk % 4 == 0 && !detail::env_switch("HEATNET_CONV_PART_T_LEGACY");
  gpu::Kernel* kt = part_t ? &dev.kernels().get(pre + "t64" + tname) : nullptr;
  // 1x1 slices of 8 column-vec4 pairs (1x1 2048->2048 @8x8 at batch 1): the loop
  // turned round, each channel's sums through the whole slice (cpu_wgrad_short, the same bits as
  // kw); HEATNET_CONV_WSHORT_LEGACY=1 keeps kw.
  const bool short_ok = kw && g.R == 1 && g.S == 1 && q4 % 2 == 0 && !round10_legacy() &&
                        !detail::env_switch("HEATNET_CONV_WSHORT_LEGACY");
  const uint32_t gx = lane_k ? ceil_div(cgroups * kblocks, kLanes) : ceil_div(cgroups, kLanes);
  const uint32_t gy = lane_k ? 1 : u32(kblocks);
  const int64_t rows = std::min(chunk, g.N) * g.P;
  const int64_t splits = wgrad_splits(int64_t(gx) * gy, rows);
  if (rowtaps_grad_weight(g, pr, dy, x, dw, chunk, splits)) return true;
  split_k_rows(dw, part_t ? g.K : 0, g.N, chunk, splits, (rows + rows_max - 1) / rows_max,
          [&](int64_t n0, int64_t nb, const Bound& part, uint32_t out_off, uint32_t sp, bool transposed) {
            Packed xs = pack_shift(pr, x, n0, nb);
            Bound yb = bind(dy, n0 * yi, nb * yi);
            TapPush push = pr.push();
            push.N = u32(nb), push.off0 = yb.off, push.off1 = xs.b.off, push.off2 = out_off;
            push.split_rows = ceil_div(nb * g.P, sp);
            const int64_t steps = push.split_rows * q4 / 2;
            const ShortTile st = short_tile(steps);
            if (short_ok && st.tk && !transposed && out_off % 8 == 0 && nb * g.P == int64_t(push.split_rows) * sp) {
              gpu::Kernel& ks = dev.kernels().get("conv2d/cpu_wgrad_short_k" + std::to_string(st.tk) + "_c" +
                                                  std::to_string(st.tc) + "_s" + std::to_string(steps));
              dev.stream().dispatch(ks,
                                    {gpu::texel(yb.span, VK_FORMAT_R32G32B32A32_SFLOAT),
                                     gpu::texel(xs.b.span, VK_FORMAT_R32G32B32A32_SFLOAT), part.span},
                                    push, {ceil_div(g.C, st.tc * kLanes), ceil_div(g.K, st.tk), sp});
              return;
            }
            gpu::Kernel& kernel = transposed                 ? *kt
                                  : kw && out_off % 8 == 0 ? *kw
                                  : kv && out_off % 4 == 0 ? *kv
                                                           : k;
            dev.stream().dispatch(kernel,
                                  {gpu::texel(yb.span, VK_FORMAT_R32G32B32A32_SFLOAT),
                                   gpu::texel(xs.b.span, VK_FORMAT_R32G32B32A32_SFLOAT), part.span},
                                  push, {gx, gy, sp});
          });
  return true;
}

}  // namespace heatnet::ops::conv
