#version 450
#extension GL_GOOGLE_include_directive : require
// adaptive_avg_forward.comp for widths that are multiples of 4 (and a window offset that is
// one): each row of a bin is read as the vec4s it touches, about a quarter of the per-lane
// loads (llvmpipe pays about the same for a vec4 load as for a scalar one). The sum adds the
// same inputs in the same order; the columns outside the bin add +0, which changes no sum
// that starts at +0, so the bits are adaptive_avg_forward.comp's.
#include "hn_index.glsl"
#include "pool_push.glsl"
layout(local_size_x = 64) in;
#ifdef TEXEL
// -DTEXEL: x through an rgba32f texel view (ops/texel_input.hpp: llvmpipe inlines imageLoad but
// loads a storage-buffer vec4 lane by lane); the same values in the same sums, so the same bits.
layout(rgba32f, binding = 0) readonly uniform imageBuffer x_t;
#define X_AT(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) readonly buffer X { vec4 x[]; };
#define X_AT(i) x[i]
#endif
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = i / (pc.OH * pc.OW), r = i % (pc.OH * pc.OW);
  uint oh = r / pc.OW, ow = r % pc.OW;
  uint h0 = oh * pc.H / pc.OH, h1 = ((oh + 1u) * pc.H + pc.OH - 1u) / pc.OH;
  uint w0 = ow * pc.W / pc.OW, w1 = ((ow + 1u) * pc.W + pc.OW - 1u) / pc.OW;
  const uint W4 = pc.W / 4u, q0 = w0 / 4u, q1 = (w1 + 3u) / 4u;
  const uint xb = pc.in_off / 4u + plane * pc.H * W4;
  float s = 0.0;
  for (uint h = h0; h < h1; ++h) {
    for (uint q = q0; q < q1; ++q) {
      const vec4 v = X_AT(xb + h * W4 + q);
      const uint c = 4u * q;
      s += c >= w0 ? v.x : 0.0;  // c < w1: q < q1
      s += c + 1u >= w0 && c + 1u < w1 ? v.y : 0.0;
      s += c + 2u >= w0 && c + 2u < w1 ? v.z : 0.0;
      s += c + 3u < w1 ? v.w : 0.0;  // c + 3 >= w0: q >= q0
    }
  }
  y[pc.out_off + i] = s / float((h1 - h0) * (w1 - w0));
}
