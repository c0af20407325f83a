#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// softmax (or with -DLOG log-softmax) over channels, one invocation per pixel; with -DQUAD
// (inner % 4 == 0) four consecutive pixels a lane as vec4s on an (inner / 4, N) grid: a
// quarter of the per-lane loads (llvmpipe pays about the same for a vec4 load as for a
// scalar one) and no per-lane division, with each pixel's arithmetic and order unchanged.
#ifdef QUAD
#define HN_REAL vec4
#endif
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
#ifdef TEXEL
// -DTEXEL (QUAD CMAX): the inputs through an rgba32f storage texel view (ops/texel_input.hpp:
// llvmpipe inlines imageLoad), the same values, so the same bits.
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define X_AT(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer Src { HN_REAL x[]; };
#define X_AT(i) x[i]
#endif
layout(std430, binding = 1) writeonly buffer Dst { HN_REAL y[]; };
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; } pc;
void main() {
#ifdef QUAD
  const uint stride = pc.inner / 4u, q = gl_GlobalInvocationID.x;
  if (q >= stride) return;
  uint base = gl_GlobalInvocationID.y * pc.C * stride + q;
#else
  const uint stride = pc.inner;
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
#endif
  HN_REAL m, s;
#ifdef CMAX
  // -DCMAX (QUAD, C <= CMAX): the inputs are read once and kept (registers: the loops unroll),
  // softmax keeps their exps too instead of computing them again; the same operations in the
  // same order, so the same bits.
  vec4 xc[CMAX];
  [[unroll]] for (uint c = 0; c < CMAX; ++c) xc[c] = c < pc.C ? X_AT(base + c * stride) : vec4(0.0);
  m = xc[0];
  [[unroll]] for (uint c = 1; c < CMAX; ++c)
    if (c < pc.C) m = max(m, xc[c]);
  s = vec4(0.0);
#ifdef LOG
  [[unroll]] for (uint c = 0; c < CMAX; ++c)
    if (c < pc.C) s += exp(xc[c] - m);
  const vec4 shift = m + log(s);
  [[unroll]] for (uint c = 0; c < CMAX; ++c)
    if (c < pc.C) y[base + c * stride] = xc[c] - shift;
#else
  [[unroll]] for (uint c = 0; c < CMAX; ++c)
    if (c < pc.C) {
      xc[c] = exp(xc[c] - m);
      s += xc[c];
    }
  const vec4 inv = 1.0 / s;
  [[unroll]] for (uint c = 0; c < CMAX; ++c)
    if (c < pc.C) y[base + c * stride] = xc[c] * inv;
#endif
#else
  hn_channel_max(x, base, pc.C, stride, m);
  hn_channel_expsum(x, base, pc.C, stride, m, s);
#ifdef LOG
  HN_REAL shift = m + log(s);
  for (uint c = 0; c < pc.C; ++c) y[base + c * stride] = x[base + c * stride] - shift;
#else
  HN_REAL inv = 1.0 / s;
  for (uint c = 0; c < pc.C; ++c) y[base + c * stride] = exp(x[base + c * stride] - m) * inv;
#endif
#endif
}
