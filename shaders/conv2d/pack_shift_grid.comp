#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// pack_shift.comp's shifted pack (the same values) without per-lane integer division, which
// llvmpipe runs as one scalar division a lane: a workgroup is 8 column vec4s x 8 rows of one
// plane = (n*Cp + c)*S + s (split once a workgroup), its lanes stepping down the plane's
// rows 8 at a time (one workgroup a row measured slower: llvmpipe's cost per workgroup).
#include "tap_push.glsl"
layout(local_size_x = 64) in;
// imageLoad: inlined by llvmpipe (texelFetch on R32F is an out-of-line call there).
layout(r32f, binding = 0) readonly uniform imageBuffer src;
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
void main() {
  const uint q4 = gl_WorkGroupID.x * 8u + (gl_LocalInvocationID.x & 7u), plane = gl_WorkGroupID.z;
  if (q4 >= pc.Q4v) return;
  const uint s = plane % pc.S, c = (plane / pc.S) % pc.Cp, n = plane / (pc.S * pc.Cp);
  const bool live = c < pc.C;
  int w[4];
  bool in_row[4];
  [[unroll]] for (int j = 0; j < 4; j++) {
    const uint q = q4 * 4u + uint(j);
    w[j] = int(q) * pc.sw + int(s) * pc.dw - pc.pw;
    in_row[j] = live && q < pc.Q && w[j] >= 0 && w[j] < int(pc.W);
  }
  const int chan0 = int(pc.off0 + (n * pc.C + min(c, pc.C - 1u)) * pc.H * pc.W);
  for (uint row = gl_LocalInvocationID.x >> 3u; row < pc.Hp; row += 8u) {
    const int h = int(row) - pc.ph;
    const bool in_col = h >= 0 && h < int(pc.H);
    vec4 v = vec4(0.0);
    [[unroll]] for (int j = 0; j < 4; j++)
      if (in_row[j] && in_col) v[j] = imageLoad(src, chan0 + h * int(pc.W) + w[j]).x;
    dst[(plane * pc.Hp + row) * pc.Q4v + q4] = v;
  }
}
