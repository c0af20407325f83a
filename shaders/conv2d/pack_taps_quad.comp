#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_ARB_gpu_shader_int64 : require
// pack_taps_grid.comp's layout (the same values) for RS = R*S taps fixed at compile time (DGRAD:
// grad-input's flipped, transposed weights) and
// channel counts % 4 == 0: a lane takes 4 output channels m0..m0+3 (workgroup y) and 4 source
// channels (x), reads the four 4*RS-float runs of w[k][c][0..RS) they span as whole vec4s and
// writes the 4*RS pack vec4s (4 source rows x RS taps) made of them; the unrolled indices pick
// components at compile time. pack_taps_grid made a lane's 32 floats from 32 scalar gathers, a
// workgroup a tap (320 workgroups for 256 -> 256 at 3x3: it was about a quarter of a batch-1
// pass); the stores are 64-bit pairs (llvmpipe stores a lane's vector a component at a time).
#include "tap_push.glsl"
#ifndef RS
#define RS 9
#endif
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer w;  // w[K][C][RS], off0 % 4 == 0
layout(std430, binding = 1) readonly buffer B { float bias[]; };
layout(std430, binding = 2) writeonly buffer Dst { u64vec2 dst[]; };  // off2 % 4 == 0
uint64_t pair(float a, float b) { return packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b))); }
u64vec2 quad(vec4 v) { return u64vec2(pair(v.x, v.y), pair(v.z, v.w)); }
void main() {
#ifdef DGRAD
  const bool dgrad = true;  // compiled apart: the component picks below must be constants
#else
  const bool dgrad = false;
#endif
  const uint nsrc = dgrad ? pc.K : pc.C, nout = dgrad ? pc.C : pc.K;  // both % 4 == 0
  const uint s4 = gl_GlobalInvocationID.x, m0 = gl_WorkGroupID.y * 4u, cols = pc.cols;
  if (s4 * 4u >= nsrc) return;
  const uint rows = RS * nsrc, blk = m0 / (4u * cols), v = (m0 / 4u) % cols;
  const uint base = (pc.off2 >> 2u) + blk * (rows + 1u) * cols + v;
  // run[x] holds the 4*RS floats w[..][..][0..RS) of one (k, 4 channels) pair: forward, k =
  // m0 + x over the lane's 4 source channels; grad-input, k = source channel 4*s4 + x over
  // m0..m0+3 (w[k][c] with c the output, taps flipped).
  vec4 run[4][RS];
  [[unroll]] for (int x = 0; x < 4; x++) {
    const uint k = dgrad ? s4 * 4u + uint(x) : m0 + uint(x), c4 = dgrad ? m0 / 4u : s4;
    const int at = int(pc.off0 >> 2u) + int((k * (pc.C / 4u) + c4) * RS);
    [[unroll]] for (int i = 0; i < RS; i++) run[x][i] = m0 < nout ? imageLoad(w, at + i) : vec4(0.0);
  }
  [[unroll]] for (int j = 0; j < 4; j++) {
    [[unroll]] for (int t = 0; t < RS; t++) {
      vec4 o;
      [[unroll]] for (int e = 0; e < 4; e++) {
        // forward: w[m0 + e][4*s4 + j][t]; grad-input: w[4*s4 + j][m0 + e][RS - 1 - t]
        const int f = dgrad ? e * RS + (RS - 1 - t) : j * RS + t;
        const int x = dgrad ? j : e;
        o[e] = run[x][f / 4][f % 4];
      }
      dst[base + ((s4 * RS + uint(t)) * 4u + uint(j)) * cols] = quad(o);
    }
  }
  if (s4 == 0u) {  // the bias row (zeros without a bias, and for grad-input)
    vec4 b = vec4(0.0);
    [[unroll]] for (int e = 0; e < 4; e++)
      if ((pc.flags & 1u) != 0u && m0 + uint(e) < nout) b[e] = bias[pc.off1 + m0 + uint(e)];
    dst[base + rows * cols] = quad(b);
  }
}
