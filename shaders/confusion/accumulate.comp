#version 450
#extension GL_GOOGLE_include_directive : require
// matrix[label * K + pred] += 1 per counted pixel (integer atomics: exact, order-free).
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer P { int pred[]; };
layout(std430, binding = 1) readonly buffer L { int labels[]; };
layout(std430, binding = 2) buffer M { uint matrix[]; };
layout(push_constant) uniform Push { uint count; uint K; int ignore_index; } pc;
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  int l = labels[i], p = pred[i];
  if (l == pc.ignore_index || l < 0 || p < 0 || uint(l) >= pc.K || uint(p) >= pc.K) return;
  atomicAdd(matrix[uint(l) * pc.K + uint(p)], 1u);
}
