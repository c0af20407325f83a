#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// CPU-device (lavapipe) 1x1 grad-input at stride 1 whose reduction (the forward's output
// channels) is exactly NC (the host checks; 1x1 512->128: 128). cpu_direct keeps a lane's TM x TN
// accumulator vec4s live across its channel loop, so on llvmpipe every one is loaded, blended
// with the loop mask and stored each trip, for four products. Here the loop is turned round (as
// cpu_wgrad_short): a lane gathers its TN column vec4s of all NC channels once (the same gathers
// as there), then walks its TM output channels one at a time in a loop, each channel's TN
// accumulators taking the whole reduction (unrolled) before they are stored. The weights are
// w^T, a row of NC along the reduction for each output channel (pack_taps_1x1's forward layout
// of w read as NC x C), a vec4 feeding 4 x TN multiply-adds. Each accumulator adds the same
// products in the same order as cpu_direct_va_1x1 (ACC_MAJOR, zero start): the same bits.
// Q % 4 == 0 and off2 % 4 == 0 (vec4 stores).
#include "tap_push.glsl"
#ifndef TM
#define TM 32
#endif
#ifndef TN
#define TN 2
#endif
#ifndef NC
#define NC 128
#endif
layout(local_size_x = 64) in;
// imageLoad, not texelFetch: llvmpipe inlines it (see cpu_direct.comp).
layout(rgba32f, binding = 0) readonly uniform imageBuffer xs;  // the source (or its pack)
layout(rgba32f, binding = 1) readonly uniform imageBuffer wt;  // w^T: [output channel][NC]
layout(std430, binding = 2) writeonly buffer Out4 { vec4 o4[]; };
#define NC4 (NC / 4)
void main() {
  const uint groups = (pc.Q4v + TN - 1) / TN;  // TN-vec4 column groups per row
  // flags & 4: channel blocks along x, cell groups along y (as cpu_direct.comp, the same sums)
  const bool blocks_x = (pc.flags & 4u) != 0u;
  const uint cell = (blocks_x ? gl_WorkGroupID.y : gl_WorkGroupID.x) * 64u + gl_LocalInvocationID.x;  // (n, p, column group)
  if (cell >= pc.N * pc.P * groups) return;
  const uint g = cell % groups, p = (cell / groups) % pc.P, n = cell / (groups * pc.P);
  const int plane = int(pc.Hp * pc.Q4v);
  const int img = int(pc.off0 / 4u) + int(n * pc.Cp) * plane + int(p * uint(pc.sh) * pc.Q4v);
  // Every source operand of the lane (column vec4s past the row's end: a valid neighbour, not stored).
  vec4 b[NC][TN];
  [[unroll]] for (int u = 0; u < TN; u++) {
    const int q = img + int(min(g * TN + uint(u), pc.Q4v - 1u));
    [[unroll]] for (int c = 0; c < NC; c++) b[c][u] = imageLoad(xs, q + c * plane);
  }
  const uint m0 = (blocks_x ? gl_WorkGroupID.x : gl_WorkGroupID.y) * TM, m_end = min(m0 + uint(TM), pc.K);
  for (uint m = m0; m < m_end; ++m) {
    const int wrow = int(pc.off1 / 4u) + int(m) * NC4;
    vec4 acc[TN];
    [[unroll]] for (int u = 0; u < TN; u++) acc[u] = vec4(0.0);
    [[unroll]] for (int c4 = 0; c4 < NC4; c4++) {
      const vec4 wv = imageLoad(wt, wrow + c4);
      [[unroll]] for (int u = 0; u < TN; u++)
        [[unroll]] for (int j = 0; j < 4; j++) acc[u] += b[4 * c4 + j][u] * wv[j];
    }
    [[unroll]] for (int u = 0; u < TN; u++) {
      const uint q0 = (g * TN + uint(u)) * 4u;
      if (q0 >= pc.Q) break;
      o4[(pc.off2 + ((n * pc.K + m) * pc.P + p) * pc.Q + q0) / 4u] = acc[u];
    }
  }
}
