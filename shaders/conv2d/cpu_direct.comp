#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// CPU-device (lavapipe) convolution as a register-tiled GEMM over the shifted pack
// (tap_push.glsl): forward, and grad-input at stride 1 (a forward convolution of dy with the
// flipped, transposed weights). Each invocation owns TN vec4s of output columns of one
// output row and TM output channels: TN*TM vec4 accumulators. Per 4 source channels of a tap
// it fetches 4*TN source vec4s (aligned, no bounds checks: the pack holds the zeros) and TM
// weight vec4s (the same for every lane), then does 4*TM*TN vec4 multiply-adds. Measured on
// llvmpipe: two column vec4s per lane nearly double the rate of one; handing the weights
// round with subgroupBroadcast instead of fetching them in every lane is 3x slower.
#include "tap_push.glsl"
#ifndef TM
#define TM 16
#endif
#ifndef TN
#define TN 1
#endif
layout(local_size_x = 64) in;
// Storage texel buffers read with imageLoad: llvmpipe inlines those loads, while every
// texelFetch on an RGBA32F uniform texel buffer is a call into a separate sampling function
// that clobbers all vector registers (seen in the generated code).
layout(rgba32f, binding = 0) readonly uniform imageBuffer xs;   // shifted pack
layout(rgba32f, binding = 1) readonly uniform imageBuffer wpk;  // pack_taps output (RAW_W: w itself)
#ifdef RAW_W
// RAW_W (1x1, channel counts % 4 == 0): the weights read where they lie, no pack_taps (whose
// pass was up to about 40% of a batch-1 1x1 2048 -> 2048 layer). Forward: w[m][c] is read as
// one vec4 along c per output channel; grad-input (DGRAD): w[k][m] with k the source already
// lies along m, as the pack would. The bias comes from its own buffer (flags & 1, offset
// split_rows). The same products in the same order as the packed kernel: the same bits.
layout(std430, binding = 3) readonly buffer Bias { float bias_in[]; };
#endif
#ifdef VEC_OUT
// Q % 4 == 0 and off2 % 4 == 0 (the host checks): the accumulators stored as vec4s, a quarter
// of the scattered stores (every per-lane store is a scatter in llvmpipe).
layout(std430, binding = 2) writeonly buffer Out4 { vec4 o4[]; };
#else
layout(std430, binding = 2) writeonly buffer Out { float o[]; };
#endif

#define TM4 (TM / 4)
void main() {
  const uint groups = (pc.Q4v + TN - 1) / TN;  // TN-vec4 column groups per row
  const uint cells = pc.N * pc.P * groups;
  // flags & 4: channel blocks along x and cell groups along y, so that llvmpipe, which hands
  // each of its threads a contiguous run of a dispatch's workgroups, splits the work by
  // image (or rows) as the pack pass and the layers around it do: a thread then reads the half
  // of the pack it may itself have written, not all of it, half written on the other core (the
  // host sets it where the source outweighs the weight pack; the same sums either way).
  const bool blocks_x = (pc.flags & 4u) != 0u;
  const uint block = blocks_x ? gl_WorkGroupID.x : gl_WorkGroupID.y;
  const uint cell = (blocks_x ? gl_WorkGroupID.y : gl_WorkGroupID.x) * 64u + gl_LocalInvocationID.x;  // (n, p, column group)
  if (cell >= cells) return;
  const uint g = cell % groups, p = (cell / groups) % pc.P, n = cell / (groups * pc.P);
  const uint m0 = block * TM;
#ifdef KFLAT
  // The reduction is (c, r, s) itself, 4 consecutive entries a step (pack_taps_grid with the
  // weights read as 1 x 1 of C*R*S channels): the pack has C channels, none padded.
  const int crs = int(pc.C * pc.R * pc.S);
  const int rows = (crs + 3) & ~3;
#else
  const int rows = int(pc.R * pc.S * pc.Cp);  // this workgroup's weight block: rows + bias
#endif
  const int wbase = int(pc.off1 / 4u) + int(block) * (rows + 1) * TM4;
  // Column vec4s past the row's end read a valid neighbour (clamped) and are not stored.
  int qofs[TN];
  [[unroll]] for (int u = 0; u < TN; u++) qofs[u] = int(min(g * TN + uint(u), pc.Q4v - 1u));
  vec4 acc[TN][TM];
  [[unroll]] for (int t = 0; t < TM4; t++) {
#ifdef RAW_W
    vec4 bias = vec4(0.0);
    [[unroll]] for (int e = 0; e < 4; e++) {
      const uint m = m0 + uint(4 * t + e);
      if ((pc.flags & 1u) != 0u && m < pc.K) bias[e] = bias_in[pc.split_rows + m];
    }
#else
    vec4 bias = imageLoad(wpk, wbase + rows * TM4 + t);
#endif
    [[unroll]] for (int u = 0; u < TN; u++) {
      acc[u][4 * t + 0] = vec4(bias.x);
      acc[u][4 * t + 1] = vec4(bias.y);
      acc[u][4 * t + 2] = vec4(bias.z);
      acc[u][4 * t + 3] = vec4(bias.w);
    }
  }
  int wi = wbase;
#ifdef RAW_W
  const int wraw = int(pc.off1 / 4u);
#endif
  const int c4n = int(pc.Cp / 4u), wstep = TM4;
  const int plane = int(pc.Hp * pc.Q4v), chan = int(pc.S) * plane;
  // 4 channels at a time through all R x S taps: their rows stay in cache across the taps.
  const int img = int(pc.off0 / 4u) + int(n * pc.Cp) * chan + int(p * uint(pc.sh) * pc.Q4v);
#if defined(KFLAT)
  // Each of a step's four entries walks (c, r, s) on its own offset (selects, no division);
  // the pad entries past C*R*S read the image's first entry, times a zero weight.
  const int rstep = int(uint(pc.dh) * pc.Q4v), S = int(pc.S), R = int(pc.R), C = int(pc.C);
  const int steps = rows / 4;
  int xo = img, s = 0, r = 0, c = 0;
  for (int step = 0; step < steps; ++step) {
    {
      {
        int xj[4];
        [[unroll]] for (int j = 0; j < 4; j++) {
          xj[j] = xo;
          ++s;
          xo += plane;
          const bool ws = s == S;
          xo += ws ? rstep - S * plane : 0;
          s = ws ? 0 : s;
          r = ws ? r + 1 : r;
          const bool wr = r == R;
          xo += wr ? chan - R * rstep : 0;
          r = wr ? 0 : r;
          c = wr ? c + 1 : c;
          const bool wc = c == C;
          xo = wc ? img : xo;
          c = wc ? 0 : c;
        }
#elif defined(FLAT_TAPS)
  // One loop over (4 channels, r, s), the tap and channel moves made by selects: nested tap
  // loops measured about half as fast on llvmpipe as this.
  const int rstep = int(uint(pc.dh) * pc.Q4v);
  const int steps = c4n * int(pc.R * pc.S), S = int(pc.S), R = int(pc.R);
  int xi = img, s = 0, r = 0;
  for (int step = 0; step < steps; ++step) {
    {
      {
#else
  for (int c4 = 0; c4 < c4n; ++c4) {
#endif
#if defined(FLAT_TAPS) || defined(KFLAT)
#elif defined(ONE_TAP)
    // 1x1: no tap loops (llvmpipe pays for entering a loop, measured ~2x on 1x1 layers).
    {
      {
        const uint r = 0u, s = 0u;
#else
    for (uint r = 0; r < pc.R; ++r) {
      for (uint s = 0; s < pc.S; ++s) {
#endif
#if !defined(FLAT_TAPS) && !defined(KFLAT)
        const int xi = img + 4 * c4 * chan + int(s) * plane + int(r * uint(pc.dh) * pc.Q4v);
#endif
        vec4 b[TN][4];
        [[unroll]] for (int u = 0; u < TN; u++)
          [[unroll]] for (int j = 0; j < 4; j++) {
#ifdef KFLAT
            b[u][j] = imageLoad(xs, xj[j] + qofs[u]);
#else
            b[u][j] = imageLoad(xs, xi + j * chan + qofs[u]);
#endif
          }
#ifdef ACC_MAJOR
        // All operands first, then each accumulator takes its four channels' products in
        // one run (the same adds in the same order as below, so the same bits).
        vec4 wv[TM4][4];
#if defined(RAW_W) && !defined(DGRAD)
        // wv[t][j][e] = w[m0 + 4t + e][4*c4 + j]: one vec4 along c per output channel,
        // channels past K clamped (read, never stored).
        [[unroll]] for (int t = 0; t < TM4; t++) {
          vec4 wr[4];
          [[unroll]] for (int e = 0; e < 4; e++)
            wr[e] = imageLoad(wpk, wraw + int(min(m0 + uint(4 * t + e), pc.K - 1u)) * c4n + c4);
          [[unroll]] for (int j = 0; j < 4; j++) wv[t][j] = vec4(wr[0][j], wr[1][j], wr[2][j], wr[3][j]);
        }
#elif defined(RAW_W)
        // wv[t][j] = w[4*c4 + j][m0 + 4t .. +3], vec4s past K clamped (never stored).
        [[unroll]] for (int t = 0; t < TM4; t++)
          [[unroll]] for (int j = 0; j < 4; j++)
            wv[t][j] = imageLoad(wpk, wraw + (4 * c4 + j) * int(pc.K / 4u) + min(int(m0 / 4u) + t, int(pc.K / 4u) - 1));
#else
        [[unroll]] for (int t = 0; t < TM4; t++)
          [[unroll]] for (int j = 0; j < 4; j++) wv[t][j] = imageLoad(wpk, wi + j * wstep + t);
#endif
        [[unroll]] for (int t = 0; t < TM4; t++) {
          [[unroll]] for (int e = 0; e < 4; e++) {
            [[unroll]] for (int u = 0; u < TN; u++) {
              vec4 a = acc[u][4 * t + e];
              [[unroll]] for (int j = 0; j < 4; j++) a += b[u][j] * wv[t][j][e];
              acc[u][4 * t + e] = a;
            }
          }
        }
#else
        [[unroll]] for (int t = 0; t < TM4; t++) {
          [[unroll]] for (int j = 0; j < 4; j++) {
            vec4 wv = imageLoad(wpk, wi + j * wstep + t);
            [[unroll]] for (int u = 0; u < TN; u++) {
              acc[u][4 * t + 0] += b[u][j] * wv.x;
              acc[u][4 * t + 1] += b[u][j] * wv.y;
              acc[u][4 * t + 2] += b[u][j] * wv.z;
              acc[u][4 * t + 3] += b[u][j] * wv.w;
            }
          }
        }
#endif
        wi += 4 * wstep;
#ifdef FLAT_TAPS
        // next s; past the last, the next r; past the last r, the next 4 channels
        ++s;
        xi += plane;
        const bool ws = s == S;
        xi += ws ? rstep - S * plane : 0;
        s = ws ? 0 : s;
        r = ws ? r + 1 : r;
        const bool wr = r == R;
        xi += wr ? 4 * chan - R * rstep : 0;
        r = wr ? 0 : r;
#endif
      }
    }
  }
#ifdef VEC_OUT
  [[unroll]] for (int u = 0; u < TN; u++) {
    const uint q0 = (g * TN + uint(u)) * 4u;
    if (q0 >= pc.Q) break;
    [[unroll]] for (int j = 0; j < TM; j++) {
      uint m = m0 + uint(j);
      if (m >= pc.K) break;
      o4[(pc.off2 + ((n * pc.K + m) * pc.P + p) * pc.Q + q0) / 4u] = acc[u][j];
    }
  }
#else
  [[unroll]] for (int u = 0; u < TN; u++) {
    const uint q0 = (g * TN + uint(u)) * 4u;
    [[unroll]] for (int j = 0; j < TM; j++) {
      uint m = m0 + uint(j);
      if (m >= pc.K) break;
      uint base = pc.off2 + ((n * pc.K + m) * pc.P + p) * pc.Q + q0;
      [[unroll]] for (int e = 0; e < 4; e++)
        if (q0 + uint(e) < pc.Q) o[base + uint(e)] = acc[u][j][e];
    }
  }
#endif
}
