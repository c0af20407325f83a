#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// d(loss)/d(logits) for hard labels: g w / den * (softmax - onehot) on counted pixels, else 0.
// With -DQUAD (inner % 4 == 0): four consecutive pixels a lane as vec4s on an (inner / 4, N)
// grid; each pixel's arithmetic is the scalar kernel's, uncounted pixels are selected to 0.
#ifdef QUAD
#define HN_REAL vec4
#define HN_INT ivec4
#else
#define HN_REAL float
#define HN_INT int
#endif
#include "hn_index.glsl"
#include "hn_channels.glsl"
layout(local_size_x = 64) in;
#ifdef TEXEL
// -DTEXEL (QUAD CMAX): logits and labels through rgba32f / rgba32i storage texel views
// (ops/texel_input.hpp: llvmpipe inlines imageLoad), the same values, so the same bits.
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
layout(rgba32i, binding = 1) readonly uniform iimageBuffer labels_t;
#define X_AT(i) imageLoad(x_t, int(i))
#define LABEL_AT(i) imageLoad(labels_t, int(i))
#else
layout(std430, binding = 0) readonly buffer X { HN_REAL x[]; };
layout(std430, binding = 1) readonly buffer L { HN_INT labels[]; };
#define X_AT(i) x[i]
#define LABEL_AT(i) labels[i]
#endif
layout(std430, binding = 2) readonly buffer G { float grad_loss[]; };
layout(std430, binding = 3) readonly buffer D { float den[]; };
layout(std430, binding = 4) writeonly buffer Gx { HN_REAL gx[]; };
#ifdef WEIGHTED
layout(std430, binding = 5) readonly buffer W { HN_REAL w[]; };
#endif
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; int ignore_index; uint mode; } pc;
#ifdef SPEC_C
// -DSPEC_C (with CMAX): the channel count as a specialization constant, so the unrolled
// channel loops end at C when llvmpipe compiles them instead of running the masked work of
// CMAX channels (llvmpipe runs a branch as masks: every skipped exp still cost its full work).
// The operations on the C channels are those of the CMAX kernel, so the bits are too.
layout(constant_id = 0) const uint kChannels = 1;
#define CH kChannels
#else
#define CH pc.C
#endif
void main() {
#ifdef QUAD
  const uint stride = pc.inner / 4u, q = gl_GlobalInvocationID.x;
  if (q >= stride) return;
  uint pix = gl_GlobalInvocationID.y * stride + q;  // the lane's pixel quad
  uint base = gl_GlobalInvocationID.y * pc.C * stride + q;
  ivec4 label = LABEL_AT(pix);
  bvec4 counted = bvec4(uvec4(notEqual(label, ivec4(pc.ignore_index))) & uvec4(greaterThanEqual(label, ivec4(0))) &
                        uvec4(lessThan(label, ivec4(pc.C))));
  vec4 weight = vec4(1.0);
#ifdef WEIGHTED
  weight = w[pix];
#endif
  vec4 coef = grad_loss[0] * weight / den[0];
  vec4 m, s;
#ifdef CMAX
  // -DCMAX (C <= CMAX): the logits are read once and their exps kept (registers: the loops
  // unroll); the same operations in the same order, so the same bits.
  vec4 xc[CMAX];
  [[unroll]] for (uint c = 0; c < CMAX; ++c) xc[c] = c < CH ? X_AT(base + c * stride) : vec4(0.0);
  m = xc[0];
  [[unroll]] for (uint c = 1; c < CMAX; ++c)
    if (c < CH) m = max(m, xc[c]);
  s = vec4(0.0);
  [[unroll]] for (uint c = 0; c < CMAX; ++c) {
    xc[c] = exp(xc[c] - m);
    if (c < CH) s += xc[c];
  }
  vec4 inv = 1.0 / s;
  [[unroll]] for (uint c = 0; c < CMAX; ++c) {
    if (c < CH)
      gx[base + c * stride] = mix(vec4(0.0), coef * (xc[c] * inv - mix(vec4(0.0), vec4(1.0), equal(label, ivec4(c)))), counted);
  }
#else
  hn_channel_max(x, base, pc.C, stride, m);
  hn_channel_expsum(x, base, pc.C, stride, m, s);
  vec4 inv = 1.0 / s;
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * stride;
    vec4 p = exp(x[i] - m) * inv;
    gx[i] = mix(vec4(0.0), coef * (p - mix(vec4(0.0), vec4(1.0), equal(label, ivec4(c)))), counted);
  }
#endif
#else
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  int label = labels[pix];
  bool counted = label != pc.ignore_index && label >= 0 && uint(label) < pc.C;
  uint base = hn_pixel_base(pix, pc.C, pc.inner);
  if (!counted) {
    for (uint c = 0; c < pc.C; ++c) gx[base + c * pc.inner] = 0.0;
    return;
  }
  float weight = 1.0;
#ifdef WEIGHTED
  weight = w[pix];
#endif
  float coef = grad_loss[0] * weight / den[0];
  float m, s;
  hn_channel_max(x, base, pc.C, pc.inner, m);
  hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
  float inv = 1.0 / s;
  for (uint c = 0; c < pc.C; ++c) {
    uint i = base + c * pc.inner;
    float p = exp(x[i] - m) * inv;
    gx[i] = coef * (p - (c == uint(label) ? 1.0 : 0.0));
  }
#endif
}
