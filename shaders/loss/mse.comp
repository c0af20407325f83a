#version 450
#extension GL_GOOGLE_include_directive : require
// Forward: d = a - b (the host then takes the scaled sum of squares). With -DBACKWARD:
// g_a = (a - b) * scale * grad_loss[0], scale = 2 / n. -DCONST: b is the push constant.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer A { float a[]; };
#ifdef CONST
#define B_AT(i) pc.target
#define OUT_BINDING 1
#else
layout(std430, binding = 1) readonly buffer B { float b[]; };
#define B_AT(i) b[i]
#define OUT_BINDING 2
#endif
layout(std430, binding = OUT_BINDING) writeonly buffer Out { float dst[]; };
#ifdef BACKWARD
layout(std430, binding = OUT_BINDING + 1) readonly buffer G { float grad_loss[]; };
#endif
layout(push_constant) uniform Push { uint count; float target; float scale; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  float d = a[i] - B_AT(i);
#ifdef BACKWARD
  dst[i] = d * pc.scale * grad_loss[0];
#else
  dst[i] = d;
#endif
}
