#version 450
#extension GL_GOOGLE_include_directive : require
// Matched edge scale (calib/loss.hpp): the blurred gradient of an image's loss over E is a
// per-image mix of the blurred RGB edges U = G*A and the blurred difference B = G*E:
// out = a U + b B + c, with (a, b, c) per image plane.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer U { float u[]; };
layout(std430, binding = 1) readonly buffer B { float blurred[]; };
layout(std430, binding = 2) readonly buffer Coef { float coef[]; };  // a, b, c per plane
layout(std430, binding = 3) writeonly buffer Out { float o[]; };
layout(push_constant) uniform Push { uint plane; uint count; } pc;

void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint p = 3u * (i / pc.plane);
  o[i] = coef[p] * u[i] + coef[p + 1u] * blurred[i] + coef[p + 2u];
}
