#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// Hard-label cross entropy per pixel: num = v w (lse - x_label), den = the pixel's share of
// the mean's denominator (see CeNormalize in loss.hpp). Summed by the host afterwards.
// With -DQUAD (inner % 4 == 0): four consecutive pixels a lane as vec4s on an (inner / 4, N)
// grid (a quarter of the per-lane loads, no per-lane division); each pixel's arithmetic is
// the scalar kernel's, and pixels that are not counted are selected to 0, not computed.
#ifdef QUAD
#define HN_REAL vec4
#define HN_INT ivec4
#define HN_BOOL bvec4
#else
#define HN_REAL float
#define HN_INT int
#define HN_BOOL bool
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
layout(std430, binding = 2) writeonly buffer Num { HN_REAL num[]; };
layout(std430, binding = 3) writeonly buffer Den { HN_REAL den[]; };
#ifdef WEIGHTED
layout(std430, binding = 4) readonly buffer W { HN_REAL w[]; };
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
  HN_INT label = LABEL_AT(pix);
  bvec4 counted = bvec4(uvec4(notEqual(label, ivec4(pc.ignore_index))) & uvec4(greaterThanEqual(label, ivec4(0))) &
                        uvec4(lessThan(label, ivec4(pc.C))));
  HN_REAL weight = vec4(1.0);
#ifdef WEIGHTED
  weight = w[pix];
#endif
  HN_REAL d = pc.mode == 2 ? vec4(1.0) : mix(vec4(0.0), pc.mode == 0 ? weight : vec4(1.0), counted);
  // The channel maximum and each pixel's label logit in one pass (the same values and order).
#ifdef CMAX
  // -DCMAX (C <= CMAX): the logits are read once and kept for the exp pass (registers: the
  // loops unroll); the same operations in the same order, so the same bits.
  vec4 xc[CMAX];
  [[unroll]] for (uint c = 0; c < CMAX; ++c) xc[c] = c < CH ? X_AT(base + c * stride) : vec4(0.0);
  HN_REAL m = xc[0], s = vec4(0.0), xl = mix(vec4(0.0), m, equal(label, ivec4(0)));
  [[unroll]] for (uint c = 1; c < CMAX; ++c) {
    if (c < CH) {
      m = max(m, xc[c]);
      xl = mix(xl, xc[c], equal(label, ivec4(c)));
    }
  }
  [[unroll]] for (uint c = 0; c < CMAX; ++c)
    if (c < CH) s += exp(xc[c] - m);
#else
  HN_REAL m = x[base], s, xl = mix(vec4(0.0), m, equal(label, ivec4(0)));
  for (uint c = 1; c < pc.C; ++c) {
    vec4 v = x[base + c * stride];
    m = max(m, v);
    xl = mix(xl, v, equal(label, ivec4(c)));
  }
  hn_channel_expsum(x, base, pc.C, stride, m, s);
#endif
  num[pix] = mix(vec4(0.0), weight * (m + log(s) - xl), counted);
  den[pix] = d;
#else
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  int label = labels[pix];
  bool counted = label != pc.ignore_index && label >= 0 && uint(label) < pc.C;
  float weight = 1.0;
#ifdef WEIGHTED
  weight = w[pix];
#endif
  float d = pc.mode == 2 ? 1.0 : (counted ? (pc.mode == 0 ? weight : 1.0) : 0.0);
  float n = 0.0;
  if (counted) {
    uint base = hn_pixel_base(pix, pc.C, pc.inner);
    float m, s;
    hn_channel_max(x, base, pc.C, pc.inner, m);
    hn_channel_expsum(x, base, pc.C, pc.inner, m, s);
    n = weight * (m + log(s) - x[base + uint(label) * pc.inner]);
  }
  num[pix] = n;
  den[pix] = d;
#endif
}
