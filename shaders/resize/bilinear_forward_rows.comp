#version 450
#extension GL_GOOGLE_include_directive : require
// Bilinear resize forward, second separable pass: y[plane][oh][ow] = a0 t[h0][ow] + a1 t[h1][ow]
// from the first pass's row terms, the one-pass kernel's arithmetic in its order, four output
// columns and four output rows a lane. Grid x = column quad, y = output row quad (the row taps
// are the same for the whole group), z = plane, 8 quads by 8 planes a group. With -DVEC4 (OW and
// the output window's offset multiples of 4) the four outputs are one vec4 store.
#include "bilinear_common.glsl"
layout(local_size_x = 8, local_size_y = 1, local_size_z = 8) in;
layout(std430, binding = 0) readonly buffer T { vec4 t[]; };
#ifdef VEC4
layout(std430, binding = 1) writeonly buffer Y { vec4 y[]; };
#else
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
#endif

void main() {
  uint q = gl_GlobalInvocationID.x, oh0 = 4u * gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  const uint OW4 = (pc.OW + 3u) / 4u;
  if (q >= OW4 || plane >= pc.count) return;  // count: planes in this dispatch
  uint tb = pc.in_off / 4u + plane * pc.H * OW4 + q;
  // Four output rows a lane; consecutive rows often share a row of t (an upsampling by 2
  // reads 3 for 4), and the taps are the group's, so a row already loaded is reused.
  uint ra = 0xffffffffu, rb = 0xffffffffu;
  vec4 va = vec4(0.0), vb = vec4(0.0);
  for (uint oh = oh0; oh < min(oh0 + 4u, pc.OH); ++oh) {
    uint h0, h1;
    float a0, a1;
    source_taps(pc.rh, oh, pc.H, h0, h1, a0, a1);
    vec4 t0 = h0 == rb ? vb : (h0 == ra ? va : t[tb + h0 * OW4]);
    vec4 t1 = h1 == h0 ? t0 : (h1 == rb ? vb : t[tb + h1 * OW4]);
    ra = h0, va = t0, rb = h1, vb = t1;
    vec4 v = a0 * t0 + a1 * t1;
#ifdef VEC4
    y[(pc.out_off + (plane * pc.OH + oh) * pc.OW) / 4u + q] = v;
#else
    uint o = pc.out_off + (plane * pc.OH + oh) * pc.OW + 4u * q;
    y[o] = v.x;
    if (4u * q + 1u < pc.OW) y[o + 1u] = v.y;
    if (4u * q + 2u < pc.OW) y[o + 2u] = v.z;
    if (4u * q + 3u < pc.OW) y[o + 3u] = v.w;
#endif
  }
}
