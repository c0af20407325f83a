#version 450
#extension GL_GOOGLE_include_directive : require
// Each pixel's share of the hard-label cross entropy mean's denominator, ce_pixel.comp's `den`
// alone: the backward needs only these, not the logits the forward reads again.
#include "hn_index.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer L { int labels[]; };
layout(std430, binding = 1) writeonly buffer Den { float den[]; };
#ifdef WEIGHTED
layout(std430, binding = 2) readonly buffer W { float w[]; };
#endif
layout(push_constant) uniform Push { uint C; uint inner; uint pixels; int ignore_index; uint mode; } pc;
void main() {
  uint pix = hn_global_index();
  if (pix >= pc.pixels) return;
  int label = labels[pix];
  bool counted = label != pc.ignore_index && label >= 0 && uint(label) < pc.C;
  float weight = 1.0;
#ifdef WEIGHTED
  weight = w[pix];
#endif
  den[pix] = pc.mode == 2 ? 1.0 : (counted ? (pc.mode == 0 ? weight : 1.0) : 0.0);
}
