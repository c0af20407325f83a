#version 450
#extension GL_GOOGLE_include_directive : require
// Max pooling backward as a gather (deterministic, no atomics). One lane owns a stride block of
// inputs (rows qh*sh + a, columns qw*sw + b) over a block-column/block-row/plane grid, and sums,
// for each, dy over the output windows that tap it and chose it, in output row-major order.
// An input at qh*sh + a is tapped by output rows qh + j where a + ph - j*sh is a tap offset:
// the j range depends on a only, so no lane divides (llvmpipe scalarises integer division)
// and the row loops are the same for the whole group.
#include "pool_push.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer DY { float dy[]; };
layout(std430, binding = 1) readonly buffer I { int idx[]; };
layout(std430, binding = 2) writeonly buffer DX { float dx[]; };

// Offsets j (ascending, [lo, hi]) of the outputs whose windows span q*s + a along one axis.
void tap_range(int a, int p, int k, int s, int d, out int lo, out int hi) {
  int n = a + p - (k - 1) * d;  // the first output's window starts at (q + j)*s - p
  lo = n >= 0 ? (n + s - 1) / s : -((-n) / s);
  hi = (a + p) / s;
}

void main() {
  uint qw = gl_GlobalInvocationID.x, qh = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  const int sh = int(pc.sh), sw = int(pc.sw), H = int(pc.H), W = int(pc.W), OH = int(pc.OH), OW = int(pc.OW);
  if (int(qw) * sw >= W) return;
  uint ob = plane * pc.OH * pc.OW, ib = plane * pc.H * pc.W;  // relative to the windows
  for (int a = 0; a < sh; ++a) {
    int ih = int(qh) * sh + a;
    if (ih >= H) break;
    int jh0, jh1;
    tap_range(a, int(pc.ph), int(pc.kh), sh, int(pc.dh), jh0, jh1);
    jh0 = max(jh0, -int(qh)), jh1 = min(jh1, OH - 1 - int(qh));
    for (int b = 0; b < sw; ++b) {
      int iw = int(qw) * sw + b;
      if (iw >= W) break;
      int jw0, jw1;
      tap_range(b, int(pc.pw), int(pc.kw), sw, int(pc.dw), jw0, jw1);
      jw0 = max(jw0, -int(qw)), jw1 = min(jw1, OW - 1 - int(qw));
      int me = ih * W + iw;
      float s = 0.0;
      for (int j = jh0; j <= jh1; ++j) {
        if (pc.dh != 1u && (a + int(pc.ph) - j * sh) % int(pc.dh) != 0) continue;
        uint orow = ob + uint(int(qh) + j) * pc.OW;
        for (int jj = jw0; jj <= jw1; ++jj) {
          if (pc.dw != 1u && (b + int(pc.pw) - jj * sw) % int(pc.dw) != 0) continue;
          uint o = orow + uint(int(qw) + jj);
          if (idx[pc.idx_off + o] == me) s += dy[pc.in_off + o];
        }
      }
      dx[pc.out_off + ib + uint(me)] = s;
    }
  }
}
