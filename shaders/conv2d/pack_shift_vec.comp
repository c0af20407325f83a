#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#ifdef STORE64
#extension GL_ARB_gpu_shader_int64 : require
#endif
// pack_shift_grid.comp's shifted pack (the same values) read by vec4s, for sources whose rows
// are whole vec4s (W % 4 == 0, off0 % 4 == 0) and column strides SW = 1 or 2: an output vec4
// takes its 4 columns w = q*SW + s*dw - pw out of the 2 (SW = 1) or 3 (SW = 2) aligned source
// vec4s around them, where pack_shift_grid makes 4 scalar loads (each a gather in llvmpipe).
// The columns' offset in the first vec4, m = (s*dw - pw) mod 4, is the same for the whole
// workgroup, so the choice among the four shuffles is a uniform branch.
#include "tap_push.glsl"
#ifndef SW
#define SW 1
#endif
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer src;
#ifdef STORE64
// Each vec4 stored as two 64-bit halves (shaderInt64): llvmpipe stores a lane's vector one
// component at a time, each with its own bounds check, so 2 components cost about half of 4.
layout(std430, binding = 1) writeonly buffer Dst { u64vec2 dst[]; };
#define HN_OUT(v) u64vec2(packUint2x32(floatBitsToUint(v.xy)), packUint2x32(floatBitsToUint(v.zw)))
#else
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
#define HN_OUT(v) (v)
#endif
void main() {
  const uint q4 = gl_WorkGroupID.x * 8u + (gl_LocalInvocationID.x & 7u), plane = gl_WorkGroupID.z;
  if (q4 >= pc.Q4v) return;
  const uint s = plane % pc.S, c = (plane / pc.S) % pc.Cp, n = plane / (pc.S * pc.Cp);
  const bool live = c < pc.C;
  const int d = int(s) * pc.dw - pc.pw, m = ((d % 4) + 4) % 4;
  const int w4 = int(pc.W) / 4, base = int(q4) * SW + (d - m) / 4;  // the first source vec4
  bool in_row[4];
  [[unroll]] for (int j = 0; j < 4; j++) {
    const int q = int(q4) * 4 + j, w = q * SW + d;
    in_row[j] = live && q < int(pc.Q) && w >= 0 && w < int(pc.W);
  }
  // Vec4s past the row's ends hold only columns outside it: any in-row vec4 will do.
  const int i0 = clamp(base, 0, w4 - 1), i1 = clamp(base + 1, 0, w4 - 1);
#if SW == 2
  const int i2 = clamp(base + 2, 0, w4 - 1);
#endif
  const int chan0 = int(pc.off0 / 4u) + int(n * pc.C + min(c, pc.C - 1u)) * int(pc.H) * w4;
  for (uint row = gl_LocalInvocationID.x >> 3u; row < pc.Hp; row += 8u) {
    const int h = int(row) - pc.ph;
    vec4 v = vec4(0.0);
    if (h >= 0 && h < int(pc.H)) {
      const int ro = chan0 + h * w4;
      const vec4 a = imageLoad(src, ro + i0), b = imageLoad(src, ro + i1);
#if SW == 2
      const vec4 e = imageLoad(src, ro + i2);
      if (m == 0) v = vec4(a.x, a.z, b.x, b.z);
      else if (m == 1) v = vec4(a.y, a.w, b.y, b.w);
      else if (m == 2) v = vec4(a.z, b.x, b.z, e.x);
      else v = vec4(a.w, b.y, b.w, e.y);
#else
      if (m == 0) v = a;
      else if (m == 1) v = vec4(a.yzw, b.x);
      else if (m == 2) v = vec4(a.zw, b.xy);
      else v = vec4(a.w, b.xyz);
#endif
      [[unroll]] for (int j = 0; j < 4; j++) v[j] = in_row[j] ? v[j] : 0.0;
    }
    dst[(plane * pc.Hp + row) * pc.Q4v + q4] = HN_OUT(v);
  }
}
