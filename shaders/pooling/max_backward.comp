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
  // Output rows whose window spans ih: oh*sh - ph <= ih <= oh*sh - ph + (kh-1)*dh, ascending;
  // with dilation, ih must also sit on a tap. Ranges, not per-tap modulo tests: this is the
  // hot loop of the ResNet stem's backward.
  int th = ih + int(pc.ph) - (int(pc.kh) - 1) * int(pc.dh);
  int oh0 = th <= 0 ? 0 : (th + int(pc.sh) - 1) / int(pc.sh);
  int oh1 = min((ih + int(pc.ph)) / int(pc.sh), int(pc.OH) - 1);
  int tw = iw + int(pc.pw) - (int(pc.kw) - 1) * int(pc.dw);
  int ow0 = tw <= 0 ? 0 : (tw + int(pc.sw) - 1) / int(pc.sw);
  int ow1 = min((iw + int(pc.pw)) / int(pc.sw), int(pc.OW) - 1);
  float s = 0.0;
  for (int oh = oh0; oh <= oh1; ++oh) {
    if (pc.dh != 1u && (ih + int(pc.ph) - oh * int(pc.sh)) % int(pc.dh) != 0) continue;
    for (int ow = ow0; ow <= ow1; ++ow) {
      if (pc.dw != 1u && (iw + int(pc.pw) - ow * int(pc.sw)) % int(pc.dw) != 0) continue;
      uint o = ob + uint(oh) * pc.OW + uint(ow);
      if (idx[pc.idx_off + o] == me) s += dy[pc.in_off + o];
    }
  }
  dx[pc.out_off + i] = s;
}
