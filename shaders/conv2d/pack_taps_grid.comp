#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// pack_taps.comp's layout (the same values), made without per-lane integer division, which
// llvmpipe runs as one scalar division a lane (pack_taps was about a quarter of a 1x1
// 2048 -> 2048 forward): workgroup (x, tap, block) with a source channel c a lane; each lane
// writes the TM = 4*cols floats of its row, dst[blk][row][0..TM), row = ((c/4)*R*S + tap)*4
// + c%4. Workgroup y == R*S makes the bias row (lane c == 0).
#include "tap_push.glsl"
layout(local_size_x = 64) in;
// imageLoad on a texel buffer: inlined by llvmpipe, cheaper than a storage-buffer load a lane.
layout(r32f, binding = 0) readonly uniform imageBuffer w;
layout(std430, binding = 1) readonly buffer B { float bias[]; };
layout(std430, binding = 2) writeonly buffer Dst { vec4 dst[]; };
void main() {
  const uint c = gl_GlobalInvocationID.x, tap = gl_WorkGroupID.y, blk = gl_WorkGroupID.z;
  const uint rs = pc.R * pc.S, rows = rs * pc.Cp, cols = pc.cols;
  const bool dgrad = (pc.flags & 2u) != 0u;
  const uint nsrc = dgrad ? pc.K : pc.C, nout = dgrad ? pc.C : pc.K;
  const bool bias_row = tap == rs;
  if (bias_row ? c != 0u : c >= pc.Cp) return;
  const uint row = bias_row ? rows : ((c >> 2u) * rs + tap) * 4u + (c & 3u);
  const uint t = dgrad ? rs - 1u - tap : tap;
  const uint out0 = (pc.off2 >> 2u) + (blk * (rows + 1u) + row) * cols;
  for (uint v = 0u; v < cols; ++v) {
    vec4 o = vec4(0.0);
    [[unroll]] for (int e = 0; e < 4; e++) {
      const uint m = blk * cols * 4u + v * 4u + uint(e);
      if (m < nout) {
        if (bias_row) {
          o[e] = (pc.flags & 1u) != 0u ? bias[pc.off1 + m] : 0.0;
        } else if (c < nsrc) {
          const uint k = dgrad ? c : m, ch = dgrad ? m : c;
          o[e] = imageLoad(w, int(pc.off0 + (k * pc.C + ch) * rs + t)).x;
        }
      }
    }
    dst[out0 + v] = o;
  }
}
