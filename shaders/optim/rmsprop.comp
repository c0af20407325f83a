#version 450
#extension GL_GOOGLE_include_directive : require
// torch.optim.RMSprop for one flat parameter buffer (see optim.hpp).
#include "hn_index.glsl"
layout(local_size_x = 256) in;
#include "hn_lanes.glsl"
#ifdef TEXEL
// -DTEXEL -DVEC4: four parameters a lane, read through rgba32f texel views of the same memory
// (ops/texel_input.hpp: llvmpipe inlines imageLoad) and written through storage buffers; each
// element's operations are the scalar kernel's, so the same bits.
layout(std430, binding = 0) writeonly buffer P { ELEM p[]; };
layout(std430, binding = 1) writeonly buffer V { ELEM square_avg[]; };
layout(std430, binding = 2) writeonly buffer M { ELEM grad_avg[]; };  // used when centered
layout(std430, binding = 3) writeonly buffer B { ELEM buf[]; };       // used when momentum > 0
layout(rgba32f, binding = 4) readonly uniform imageBuffer p_t;
layout(rgba32f, binding = 5) readonly uniform imageBuffer g_t;
layout(rgba32f, binding = 6) readonly uniform imageBuffer v_t;
layout(rgba32f, binding = 7) readonly uniform imageBuffer m_t;
layout(rgba32f, binding = 8) readonly uniform imageBuffer b_t;
#define P_AT(i) imageLoad(p_t, int(i))
#define G_AT(i) imageLoad(g_t, int(i))
#define V_AT(i) imageLoad(v_t, int(i))
#define M_AT(i) imageLoad(m_t, int(i))
#define B_AT(i) imageLoad(b_t, int(i))
#else
layout(std430, binding = 0) buffer P { ELEM p[]; };
layout(std430, binding = 1) readonly buffer G { ELEM g[]; };
layout(std430, binding = 2) buffer V { ELEM square_avg[]; };
layout(std430, binding = 3) buffer M { ELEM grad_avg[]; };  // used when centered
layout(std430, binding = 4) buffer B { ELEM buf[]; };       // used when momentum > 0
#define P_AT(i) p[i]
#define G_AT(i) g[i]
#define V_AT(i) square_avg[i]
#define M_AT(i) grad_avg[i]
#define B_AT(i) buf[i]
#endif
layout(push_constant) uniform Push {
  uint count; float lr; float alpha; float eps; float weight_decay; float momentum; uint centered;
} pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  ELEM w = P_AT(i);
  ELEM d = G_AT(i);
  if (pc.weight_decay != 0.0) d = d + pc.weight_decay * w;
  ELEM v = pc.alpha * V_AT(i) + (1.0 - pc.alpha) * d * d;
  square_avg[i] = v;
  ELEM avg;
  if (pc.centered != 0) {
    ELEM m = M_AT(i);
    m = m + (1.0 - pc.alpha) * (d - m);  // lerp, as torch
    grad_avg[i] = m;
    avg = sqrt(v - m * m) + pc.eps;
  } else {
    avg = sqrt(v) + pc.eps;
  }
  if (pc.momentum > 0.0) {
    ELEM b = pc.momentum * B_AT(i) + d / avg;
    buf[i] = b;
    p[i] = w - pc.lr * b;
  } else {
    p[i] = w - pc.lr * d / avg;
  }
}
