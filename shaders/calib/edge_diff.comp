#version 450
#extension GL_GOOGLE_include_directive : require
// Calibration loss, step 2: E = M (|grad R| - |grad S|) with central differences on the RGB
// grid where the pixel and its four neighbours are sampled; E = |grad R| (no thermal edge)
// where the pixel has depth but not all five are sampled, so that moving RGB pixels out of
// the thermal image costs their edges instead of removing them from the loss; 0 without
// depth and on the border. Backward coefficients c = dE / d(gx, gy) = -(gx, gy) / |grad S|.
// -DROWS: the fast layout (calib_rows.glsl), inputs read through storage texel buffers.
#include "hn_index.glsl"
#ifdef ROWS
layout(local_size_x = 64) in;
layout(r32f, binding = 0) readonly uniform imageBuffer s_img;  // S, Su, Sv, M0 planes
layout(r32f, binding = 1) readonly uniform imageBuffer redge_img;
#define SMP(i) imageLoad(s_img, int(i)).x
#define REDGE(i) imageLoad(redge_img, int(i)).x
#else
layout(local_size_x = 512) in;
layout(std430, binding = 0) readonly buffer Sampled { float s[]; };  // S, Su, Sv, M0 planes
layout(std430, binding = 1) readonly buffer RgbEdge { float redge[]; };
#define SMP(i) s[i]
#define REDGE(i) redge[i]
#endif
layout(std430, binding = 2) writeonly buffer E { float e[]; };
layout(std430, binding = 3) writeonly buffer C { float c[]; };  // 2 planes: cx, cy
layout(push_constant) uniform Push { uint W; uint H; uint count; } pc;
#include "calib_rows.glsl"

void main() {
#ifdef ROWS
  CALIB_ROW_PIXEL(x, y, b, i);
#else
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint x = i % pc.W, y = (i / pc.W) % pc.H;
#endif
  float E = 0.0, cx = 0.0, cy = 0.0;
  uint m = 3u * pc.count;
  bool inner = x > 0u && x + 1u < pc.W && y > 0u && y + 1u < pc.H;
  if (inner && SMP(m + i) == 1.0 && SMP(m + i - 1u) == 1.0 && SMP(m + i + 1u) == 1.0 && SMP(m + i - pc.W) == 1.0 &&
      SMP(m + i + pc.W) == 1.0) {
    float gx = 0.5 * (SMP(i + 1u) - SMP(i - 1u)), gy = 0.5 * (SMP(i + pc.W) - SMP(i - pc.W));
    float mag = sqrt(gx * gx + gy * gy + 1e-6);
    E = REDGE(i) - mag;
    cx = -gx / mag;
    cy = -gy / mag;
  } else if (inner && SMP(m + i) > 0.0) {
    E = REDGE(i);
  }
  e[i] = E;
  c[i] = cx;
  c[pc.count + i] = cy;
}
