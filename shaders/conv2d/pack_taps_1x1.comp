#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// pack_taps_grid.comp's layout for 1x1 weights whose channel counts are multiples of 4, read
// as vec4s (a quarter of the loads; the 2048 x 2048 pack was about half of a batch-1 forward):
// a lane takes source channels 4*c4 .. 4*c4+3 (rows of the pack) and, for each vec4 of output
// channels m0 .. m0+3, loads 4 vec4s and writes 4. Forward: w[m][c] lies along c, so the
// four are transposed; grad-input: w[k][m] with k the source already lies along m.
// Workgroup y == 1 makes the bias row (lane 0).
#include "tap_push.glsl"
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer w;  // off0 % 4 == 0
layout(std430, binding = 1) readonly buffer B { float bias[]; };
layout(std430, binding = 2) writeonly buffer Dst { vec4 dst[]; };
void main() {
  const uint c4 = gl_GlobalInvocationID.x, blk = gl_WorkGroupID.z, rows = pc.Cp, cols = pc.cols;
  const bool dgrad = (pc.flags & 2u) != 0u;
  const uint nout = dgrad ? pc.C : pc.K;  // a multiple of 4
  const uint base = (pc.off2 >> 2u) + blk * (rows + 1u) * cols;
  if (gl_WorkGroupID.y == 1u) {
    if (c4 != 0u) return;
    for (uint v = 0u; v < cols; ++v) {
      vec4 o = vec4(0.0);
      [[unroll]] for (int e = 0; e < 4; e++) {
        const uint m = blk * cols * 4u + v * 4u + uint(e);
        if (m < nout && (pc.flags & 1u) != 0u) o[e] = bias[pc.off1 + m];
      }
      dst[base + rows * cols + v] = o;
    }
    return;
  }
  if (c4 * 4u >= rows) return;
  const int w0 = int(pc.off0 >> 2u);
  for (uint v = 0u; v < cols; ++v) {
    const uint m0 = blk * cols * 4u + v * 4u;
    vec4 r[4] = vec4[4](vec4(0.0), vec4(0.0), vec4(0.0), vec4(0.0));
    if (m0 < nout) {
      if (dgrad) {
        [[unroll]] for (int j = 0; j < 4; j++) r[j] = imageLoad(w, w0 + int(((c4 * 4u + uint(j)) * pc.C + m0) >> 2u));
      } else {
        vec4 a[4];
        [[unroll]] for (int e = 0; e < 4; e++) a[e] = imageLoad(w, w0 + int(((m0 + uint(e)) * pc.C + c4 * 4u) >> 2u));
        [[unroll]] for (int j = 0; j < 4; j++) r[j] = vec4(a[0][j], a[1][j], a[2][j], a[3][j]);
      }
    }
    [[unroll]] for (int j = 0; j < 4; j++) dst[base + (c4 * 4u + uint(j)) * cols + v] = r[j];
  }
}
