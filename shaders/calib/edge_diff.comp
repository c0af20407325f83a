#version 450
#extension GL_GOOGLE_include_directive : require
// Calibration loss, step 2: E = M (|grad R| - |grad S|) with central differences on the RGB
// grid, M = 1 where the pixel and its four neighbours are sampled (0 on the border); and the
// backward coefficients c = dE / d(gx, gy) = -M (gx, gy) / |grad S|.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Sampled { float s[]; };  // S, Su, Sv, M0 planes
layout(std430, binding = 1) readonly buffer RgbEdge { float redge[]; };
layout(std430, binding = 2) writeonly buffer E { float e[]; };
layout(std430, binding = 3) writeonly buffer C { float c[]; };  // 2 planes: cx, cy
layout(push_constant) uniform Push { uint W; uint H; uint count; } pc;

void main() {
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint x = i % pc.W, y = (i / pc.W) % pc.H;
  float E = 0.0, cx = 0.0, cy = 0.0;
  uint m = 3u * pc.count;
  if (x > 0u && x + 1u < pc.W && y > 0u && y + 1u < pc.H && s[m + i] > 0.0 && s[m + i - 1u] > 0.0 &&
      s[m + i + 1u] > 0.0 && s[m + i - pc.W] > 0.0 && s[m + i + pc.W] > 0.0) {
    float gx = 0.5 * (s[i + 1u] - s[i - 1u]), gy = 0.5 * (s[i + pc.W] - s[i - pc.W]);
    float mag = sqrt(gx * gx + gy * gy + 1e-6);
    E = redge[i] - mag;
    cx = -gx / mag;
    cy = -gy / mag;
  }
  e[i] = E;
  c[i] = cx;
  c[pc.count + i] = cy;
}
