#version 450
#extension GL_GOOGLE_include_directive : require
// torch.optim.Adam / AdamW for one flat parameter buffer (see optim.hpp). The host passes
// step_size = lr / (1 - beta1^t) and bc2_sqrt = sqrt(1 - beta2^t), computed in double.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
#include "hn_lanes.glsl"
#ifdef TEXEL
// -DTEXEL -DVEC4: four parameters a lane, read through rgba32f texel views of the same memory
// (ops/texel_input.hpp: llvmpipe inlines imageLoad) and written through storage buffers; each
// element's operations are the scalar kernel's, so the same bits.
layout(std430, binding = 0) writeonly buffer P { ELEM p[]; };
layout(std430, binding = 1) writeonly buffer M { ELEM exp_avg[]; };
layout(std430, binding = 2) writeonly buffer V { ELEM exp_avg_sq[]; };
layout(std430, binding = 3) writeonly buffer X { ELEM max_exp_avg_sq[]; };  // used with amsgrad
layout(rgba32f, binding = 4) readonly uniform imageBuffer p_t;
layout(rgba32f, binding = 5) readonly uniform imageBuffer g_t;
layout(rgba32f, binding = 6) readonly uniform imageBuffer m_t;
layout(rgba32f, binding = 7) readonly uniform imageBuffer v_t;
layout(rgba32f, binding = 8) readonly uniform imageBuffer x_t;
#define P_AT(i) imageLoad(p_t, int(i))
#define G_AT(i) imageLoad(g_t, int(i))
#define M_AT(i) imageLoad(m_t, int(i))
#define V_AT(i) imageLoad(v_t, int(i))
#define X_AT(i) imageLoad(x_t, int(i))
#else
layout(std430, binding = 0) buffer P { ELEM p[]; };
layout(std430, binding = 1) readonly buffer G { ELEM g[]; };
layout(std430, binding = 2) buffer M { ELEM exp_avg[]; };
layout(std430, binding = 3) buffer V { ELEM exp_avg_sq[]; };
layout(std430, binding = 4) buffer X { ELEM max_exp_avg_sq[]; };  // used with amsgrad
#define P_AT(i) p[i]
#define G_AT(i) g[i]
#define M_AT(i) exp_avg[i]
#define V_AT(i) exp_avg_sq[i]
#define X_AT(i) max_exp_avg_sq[i]
#endif
layout(push_constant) uniform Push {
  uint count; float lr; float beta1; float beta2; float eps; float weight_decay;
  float step_size; float bc2_sqrt; uint amsgrad; uint decoupled;
} pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  ELEM w = P_AT(i);
  ELEM d = G_AT(i);
  if (pc.weight_decay != 0.0) {
    if (pc.decoupled != 0) w = w * (1.0 - pc.lr * pc.weight_decay);
    else d = d + pc.weight_decay * w;
  }
  ELEM m = M_AT(i);
  m = m + (1.0 - pc.beta1) * (d - m);  // lerp, as torch
  ELEM v = pc.beta2 * V_AT(i) + (1.0 - pc.beta2) * d * d;
  exp_avg[i] = m;
  exp_avg_sq[i] = v;
  if (pc.amsgrad != 0) {
    v = max(X_AT(i), v);
    max_exp_avg_sq[i] = v;
  }
  ELEM denom = sqrt(v) / pc.bc2_sqrt + pc.eps;
  p[i] = w - pc.step_size * m / denom;
}
