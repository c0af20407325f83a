#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_shader_subgroup_ballot : require
// CPU-device (lavapipe) convolution as a register-tiled GEMM over the shifted pack
// (tap_push.glsl): forward, and grad-input at stride 1 (a forward convolution of dy with the
// flipped, transposed weights). Each invocation owns TN vec4s of output columns of one
// output row and TM output channels: TN*TM vec4 accumulators. Per 4 source channels of a tap
// it fetches 4*TN source vec4s (aligned, no bounds checks: the pack holds the zeros).
// On llvmpipe a texel fetch costs about as much as eight vec4 multiply-adds, so the TM
// weight vec4s of the step (the same for every lane) are not fetched by every lane: each of
// 8 subgroup lanes fetches TM/8 of them and subgroupBroadcast (a register extract) hands
// them round. Needs a subgroup size of at least 8 and every lane active: lanes past the
// end compute a clamped cell and store nothing.
#include "tap_push.glsl"
#ifndef TM
#define TM 16
#endif
#ifndef TN
#define TN 1
#endif
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer xs;   // RGBA32F shifted pack
layout(binding = 1) uniform samplerBuffer wpk;  // RGBA32F pack_taps output
layout(std430, binding = 2) writeonly buffer Out { float o[]; };

#define TM4 (TM / 4)
// The weight vec4 (row j of the 4-channel block, output channels 4t..4t+3) is element
// e = j*TM4 + t of the block: fetched by lane e % 8 as its (e / 8)-th.
#define STEP(j, t)                                                                  \
  {                                                                                 \
    vec4 wv = subgroupBroadcast(mine[((j) * TM4 + (t)) / 8], ((j) * TM4 + (t)) % 8); \
    [[unroll]] for (int u = 0; u < TN; u++) {                                       \
      acc[u][4 * (t) + 0] += b[u][j] * wv.x;                                        \
      acc[u][4 * (t) + 1] += b[u][j] * wv.y;                                        \
      acc[u][4 * (t) + 2] += b[u][j] * wv.z;                                        \
      acc[u][4 * (t) + 3] += b[u][j] * wv.w;                                        \
    }                                                                               \
  }
#define COLUMN(t) STEP(0, t) STEP(1, t) STEP(2, t) STEP(3, t)

void main() {
  const uint groups = (pc.Q4v + TN - 1) / TN;  // TN-vec4 column groups per row
  const uint cells = pc.N * pc.P * groups;
  const uint cell = min(gl_GlobalInvocationID.x, cells - 1u);  // (n, p, column group)
  const uint g = cell % groups, p = (cell / groups) % pc.P, n = cell / (groups * pc.P);
  const uint m0 = gl_WorkGroupID.y * TM, cols = pc.cols;
  const int plane = int(pc.Hp * pc.Q4v), slab = int(pc.N * pc.Cp) * plane;
  const int lane = int(gl_SubgroupInvocationID & 7u);
  int wofs[TM / 8];
  [[unroll]] for (int u = 0; u < TM / 8; u++) {
    int e = lane + 8 * u;
    wofs[u] = (e / TM4) * int(cols) + e % TM4;
  }
  // Column vec4s past the row's end read a valid neighbour (clamped) and are not stored.
  int qofs[TN];
  [[unroll]] for (int u = 0; u < TN; u++) qofs[u] = int(min(g * TN + uint(u), pc.Q4v - 1u));
  vec4 acc[TN][TM];
  [[unroll]] for (int t = 0; t < TM4; t++) {
    vec4 bias = texelFetch(wpk, int(pc.R * pc.S * pc.Cp * cols + m0 / 4u) + t);
    [[unroll]] for (int u = 0; u < TN; u++) {
      acc[u][4 * t + 0] = vec4(bias.x);
      acc[u][4 * t + 1] = vec4(bias.y);
      acc[u][4 * t + 2] = vec4(bias.z);
      acc[u][4 * t + 3] = vec4(bias.w);
    }
  }
  int wi = int(m0 / 4u);
  const int c4n = int(pc.Cp / 4u), wstep = int(cols);
  for (uint r = 0; r < pc.R; ++r) {
    for (uint s = 0; s < pc.S; ++s) {
      int xi = int(pc.off0 / 4u) + int(s) * slab + int(n * pc.Cp) * plane + int((p * uint(pc.sh) + r * uint(pc.dh)) * pc.Q4v);
      for (int c4 = 0; c4 < c4n; ++c4, xi += 4 * plane, wi += 4 * wstep) {
        vec4 b[TN][4];
        [[unroll]] for (int u = 0; u < TN; u++)
          [[unroll]] for (int j = 0; j < 4; j++) b[u][j] = texelFetch(xs, xi + j * plane + qofs[u]);
        vec4 mine[TM / 8];
        [[unroll]] for (int u = 0; u < TM / 8; u++) mine[u] = texelFetch(wpk, wi + wofs[u]);
        COLUMN(0) COLUMN(1)
#if TM > 8
        COLUMN(2) COLUMN(3)
#endif
#if TM > 16
        COLUMN(4) COLUMN(5) COLUMN(6) COLUMN(7)
#endif
      }
    }
  }
  if (gl_GlobalInvocationID.x >= cells) return;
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
}
