#version 450
#extension GL_GOOGLE_include_directive : require
// torch.optim.SGD for one flat parameter buffer (see optim.hpp).
#include "hn_index.glsl"
layout(local_size_x = 256) in;
#include "hn_lanes.glsl"
#ifdef TEXEL
// -DTEXEL -DVEC4: four parameters a lane, read through rgba32f texel views of the same memory
// (ops/texel_input.hpp: llvmpipe inlines imageLoad) and written through storage buffers; each
// element's operations are the scalar kernel's, so the same bits.
layout(std430, binding = 0) writeonly buffer P { ELEM p[]; };
layout(std430, binding = 1) writeonly buffer B { ELEM buf[]; };
layout(rgba32f, binding = 2) readonly uniform imageBuffer p_t;
layout(rgba32f, binding = 3) readonly uniform imageBuffer g_t;
layout(rgba32f, binding = 4) readonly uniform imageBuffer b_t;
#define P_AT(i) imageLoad(p_t, int(i))
#define G_AT(i) imageLoad(g_t, int(i))
#define B_AT(i) imageLoad(b_t, int(i))
#else
layout(std430, binding = 0) buffer P { ELEM p[]; };
layout(std430, binding = 1) readonly buffer G { ELEM g[]; };
layout(std430, binding = 2) buffer B { ELEM buf[]; };  // unused without momentum
#define P_AT(i) p[i]
#define G_AT(i) g[i]
#define B_AT(i) buf[i]
#endif
layout(push_constant) uniform Push {
  uint count; float lr; float momentum; float dampening; float weight_decay; uint nesterov; uint first;
} pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  ELEM w = P_AT(i);
  ELEM d = G_AT(i);
  if (pc.weight_decay != 0.0) d = d + pc.weight_decay * w;
  if (pc.momentum != 0.0) {
    ELEM b = pc.first != 0 ? d : pc.momentum * B_AT(i) + (1.0 - pc.dampening) * d;
    buf[i] = b;
    d = pc.nesterov != 0 ? d + pc.momentum * b : b;
  }
  p[i] = w - pc.lr * d;
}
