#version 450
#extension GL_GOOGLE_include_directive : require
// Bilinear resize backward as a gather (deterministic): one input element per lane visits the
// output rows and columns whose source taps can reach it (a bound from the inverse map, widened
// by 2 and then checked exactly with the forward's own tap computation).
#include "hn_index.glsl"
#include "bilinear_common.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) writeonly buffer DX { float dx[]; };

// Outputs [lo, hi) that may tap input index `i` along one axis.
void candidates(float scale, uint i, uint out_size, out uint lo, out uint hi) {
  if (scale <= 0.0) {
    lo = 0u;
    hi = out_size;
    return;
  }
  float off = pc.align_corners != 0u ? 0.0 : 0.5;
  // Taps reach i when the source coordinate lies in [i - 1, i + 1].
  float a = (float(i) - 1.0 + off) / scale - off;
  float b = (float(i) + 1.0 + off) / scale - off;
  lo = uint(max(floor(a) - 2.0, 0.0));
  hi = uint(min(max(ceil(b) + 3.0, 0.0), float(out_size)));
}

void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = i / (pc.H * pc.W), r = i % (pc.H * pc.W);
  uint h = r / pc.W, w = r % pc.W;
  uint oh0, oh1, ow0, ow1;
  candidates(pc.rh, h, pc.OH, oh0, oh1);
  candidates(pc.rw, w, pc.OW, ow0, ow1);
  uint ob = pc.in_off + plane * pc.OH * pc.OW;
  float s = 0.0;
  for (uint oh = oh0; oh < oh1; ++oh) {
    uint i0, i1;
    float l0, l1;
    source_taps(pc.rh, oh, pc.H, i0, i1, l0, l1);
    if (i0 != h && i1 != h) continue;
    float wh = (i0 == h ? l0 : 0.0) + (i1 == h ? l1 : 0.0);
    float row = 0.0;
    for (uint ow = ow0; ow < ow1; ++ow) {
      uint j0, j1;
      float m0, m1;
      source_taps(pc.rw, ow, pc.W, j0, j1, m0, m1);
      if (j0 != w && j1 != w) continue;
      float ww = (j0 == w ? m0 : 0.0) + (j1 == w ? m1 : 0.0);
      row += ww * dy[ob + oh * pc.OW + ow];
    }
    s += wh * row;
  }
  dx[pc.out_off + i] = s;
}
