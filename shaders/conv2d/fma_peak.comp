#version 450
#extension GL_EXT_control_flow_attributes : require
// FMA throughput of this device: NACC independent vec4 accumulators, 8 steps unrolled per
// iteration: NACC * 8 * 4 * 2 flops per invocation per iteration. With FLAT the FLAT
// iterations are unrolled too (no dynamic loop: llvmpipe's loop bookkeeping is then absent,
// and fewer accumulators avoid register spills). The bench reports the best variant. The
// result is written so the compiler cannot drop the work.
#ifndef NACC
#define NACC 8
#endif
layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint iters; float m; float c; } pc;
layout(std430, binding = 0) writeonly buffer Out { vec4 o[]; };
void main() {
  uint gid = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
  vec4 acc[NACC];
  [[unroll]] for (int j = 0; j < NACC; j++) acc[j] = vec4(float(gid) * 1e-6 + float(j)) + vec4(0.0, 0.5, 0.25, 0.125);
  vec4 m = vec4(pc.m), c = vec4(pc.c);
#ifdef FLAT
  [[unroll]] for (uint i = 0; i < FLAT; i++) {
#else
  for (uint i = 0; i < pc.iters; i++) {
#endif
    [[unroll]] for (int u = 0; u < 8; u++) {
      [[unroll]] for (int j = 0; j < NACC; j++) acc[j] = fma(acc[j], m, c);
    }
  }
  vec4 s = acc[0];
  [[unroll]] for (int j = 1; j < NACC; j++) s += acc[j];
  o[gid] = s;
}
