#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The shifted pack (tap_push.glsl) of the source: one vec4 of output columns per
// invocation. It lets cpu_direct and cpu_wgrad_x read every operand as one aligned vec4
// with no bounds checks in their inner loops; it costs S/sw copies of the source.
#include "hn_index.glsl"
#include "tap_push.glsl"
layout(local_size_x = 64) in;
// imageLoad: inlined by llvmpipe (texelFetch on R32F is an out-of-line call there).
layout(r32f, binding = 0) readonly uniform imageBuffer src;
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.S * pc.N * pc.Cp * pc.Hp * pc.Q4v) return;
  uint q4 = i % pc.Q4v, t = i / pc.Q4v;
  uint row = t % pc.Hp;
  t /= pc.Hp;
  uint s = t % pc.S;
  t /= pc.S;
  uint c = t % pc.Cp, n = t / pc.Cp;
  int h = int(row) - pc.ph;
  vec4 v = vec4(0.0);
  if (c < pc.C && h >= 0 && h < int(pc.H)) {
    int base = int(pc.off0 + ((n * pc.C + c) * pc.H + uint(h)) * pc.W);
    [[unroll]] for (int j = 0; j < 4; j++) {
      uint q = q4 * 4u + uint(j);
      int w = int(q) * pc.sw + int(s) * pc.dw - pc.pw;
      if (q < pc.Q && w >= 0 && w < int(pc.W)) v[j] = imageLoad(src, base + w).x;
    }
  }
  dst[i] = v;
}
