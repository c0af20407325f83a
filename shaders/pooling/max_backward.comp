#version 450
#extension GL_GOOGLE_include_directive : require
// Max pooling backward as a gather (deterministic, no atomics): one input element per lane
// sums dy over the output windows that tap it and chose it, in output row-major order.
#include "hn_index.glsl"
#include "pool_push.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) readonly buffer I { int idx[]; };
layout(std430, binding = 2) writeonly buffer DX { float dx[]; };
void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint plane = i / (pc.H * pc.W), r = i % (pc.H * pc.W);
  int ih = int(r / pc.W), iw = int(r % pc.W);
  int me = int(r);
  uint ob = plane * pc.OH * pc.OW;
  float s = 0.0;
  // Tap a of output row oh reads ih = oh*sh - ph + a*dh; descending a gives ascending oh.
  for (int a = int(pc.kh) - 1; a >= 0; --a) {
    int th = ih + int(pc.ph) - a * int(pc.dh);
    if (th < 0 || th % int(pc.sh) != 0) continue;
    int oh = th / int(pc.sh);
    if (oh >= int(pc.OH)) continue;
    for (int b = int(pc.kw) - 1; b >= 0; --b) {
      int tw = iw + int(pc.pw) - b * int(pc.dw);
      if (tw < 0 || tw % int(pc.sw) != 0) continue;
      int ow = tw / int(pc.sw);
      if (ow >= int(pc.OW)) continue;
      uint o = ob + uint(oh) * pc.OW + uint(ow);
      if (idx[pc.idx_off + o] == me) s += dy[pc.in_off + o];
    }
  }
  dx[pc.out_off + i] = s;
}
