#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#ifdef STORE64
#extension GL_ARB_gpu_shader_int64 : require
#endif
// pack_shift_vec.comp's shifted pack (the same values) with all S column taps of a channel
// row made by one lane from one set of loads: NS (= S), DW (column dilation) and PW (column
// padding) are compiled in, so each tap's source vec4s and shuffle are constants. The S copies
// of a row read overlapping source vec4s: pack_shift_vec gathers 2 (SW = 1) or 3 (SW = 2) a
// copy, this kernel NL for all of them (3x3 with padding 1: 3 for 3 copies, the 7x7 stride-2
// stem: 4 for 7), and every per-lane vec4 load is a gather in llvmpipe.
#include "tap_push.glsl"
#ifndef SW
#define SW 1
#endif
// tap s reads source columns q*SW + s*DW - PW: from vec4 q4*SW + FLOOR4(s*DW - PW) on
#define FLOOR4(d) (((d) - ((((d) % 4) + 4) % 4)) / 4)
const int B0 = FLOOR4(-PW), NL = FLOOR4((NS - 1) * DW - PW) - B0 + SW + 1;
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer src;
#ifdef STORE64
// Each vec4 stored as two 64-bit halves (shaderInt64), as pack_shift_vec's _64 variants.
layout(std430, binding = 1) writeonly buffer Dst { u64vec2 dst[]; };
#define HN_OUT(v) u64vec2(packUint2x32(floatBitsToUint(v.xy)), packUint2x32(floatBitsToUint(v.zw)))
#else
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
#define HN_OUT(v) (v)
#endif
void main() {
#ifdef ROW_HALVES
  // Workgroup z = (image, half of the rows), y = a pair of channels (lanes 32-63 the second): a
  // dispatch's workgroups run image-major and then row-major, as cpu_direct's (n, p) cells with
  // its channel blocks along x, so each of llvmpipe's threads writes the part of the pack it
  // then reads, even for one image (same count of workgroups and rows a lane as below).
  const uint n = gl_WorkGroupID.z >> 1u, half_rows = (pc.Hp + 1u) >> 1u;
  const uint row_begin = (gl_WorkGroupID.z & 1u) * half_rows, row_end = min(row_begin + half_rows, pc.Hp);
  const uint c = gl_WorkGroupID.y * 2u + (gl_LocalInvocationID.x >> 5u), chan = n * pc.Cp + c;
  const uint q4 = gl_WorkGroupID.x * 8u + (gl_LocalInvocationID.x & 7u), phase = (gl_LocalInvocationID.x >> 3u) & 3u;
  const uint row_step = 4u;
  if (q4 >= pc.Q4v || c >= pc.Cp) return;
#else
  const uint q4 = gl_WorkGroupID.x * 8u + (gl_LocalInvocationID.x & 7u), chan = gl_WorkGroupID.z;  // n * Cp + c
  const uint row_begin = 0u, row_end = pc.Hp, phase = gl_LocalInvocationID.x >> 3u, row_step = 8u;
  if (q4 >= pc.Q4v) return;
  const uint c = chan % pc.Cp, n = chan / pc.Cp;
#endif
  const bool live = c < pc.C;
  const int w4 = int(pc.W) / 4, first = int(q4) * SW + B0;
  int idx[NL];  // the source vec4s, clamped into the row (their columns outside it are zeroed)
  [[unroll]] for (int i = 0; i < NL; i++) idx[i] = clamp(first + i, 0, w4 - 1);
  const int chan0 = int(pc.off0 / 4u) + int(n * pc.C + min(c, pc.C - 1u)) * int(pc.H) * w4;
  for (uint row = row_begin + phase; row < row_end; row += row_step) {
    const int h = int(row) - pc.ph;
    const bool in_h = live && h >= 0 && h < int(pc.H);
    float f[NL * 4];
    {
      const int ro = chan0 + clamp(h, 0, int(pc.H) - 1) * w4;
      [[unroll]] for (int i = 0; i < NL; i++) {
        const vec4 a = imageLoad(src, ro + idx[i]);
        f[4 * i] = a.x, f[4 * i + 1] = a.y, f[4 * i + 2] = a.z, f[4 * i + 3] = a.w;
      }
    }
    [[unroll]] for (int s = 0; s < NS; s++) {
      const int d = s * DW - PW, e0 = d - 4 * B0;  // column j's element: e0 + j*SW
      vec4 v;
      [[unroll]] for (int j = 0; j < 4; j++) {
        const int q = int(q4) * 4 + j, w = q * SW + d;
        v[j] = in_h && q < int(pc.Q) && w >= 0 && w < int(pc.W) ? f[e0 + j * SW] : 0.0;
      }
      dst[((chan * pc.S + uint(s)) * pc.Hp + row) * pc.Q4v + q4] = HN_OUT(v);
    }
  }
}
