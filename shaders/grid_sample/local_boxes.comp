#version 450
#extension GL_GOOGLE_include_directive : require
// The local input-gradient path's first pre-pass (same-size grids, W % 8 == 0): for each run of
// 8 output columns of each tile row of TILE rows, the range of the corner displacements
// (dx, dy) = (x0 - x, y0 - y) of the samples with a corner inside the input (the others add
// nothing). None stores an empty range (min > max). The grid is read as rgba32f texels (two
// points a load). Groups: (runs of a row / 64, tile rows, N).
layout(local_size_x = 64) in;
#define TILE 16u
layout(rgba32f, binding = 0) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 1) writeonly buffer Boxes { ivec4 box[]; };  // (dx min, dx max, dy min, dy max)
#include "bilinear.glsl"
void main() {
  uint rx = gl_GlobalInvocationID.x, ty = gl_WorkGroupID.y, n = gl_WorkGroupID.z;
  if (rx >= pc.Wout / 8u) return;
  ivec4 r = ivec4(1 << 30, -(1 << 30), 1 << 30, -(1 << 30));
  uint y1 = min(ty * TILE + TILE, pc.Hout);
  for (uint y = ty * TILE; y < y1; ++y) {
    uint t0 = ((n * pc.Hout + y) * pc.Wout + 8u * rx) / 2u;
    for (uint m = 0; m < 4u; ++m) {
      vec4 t = imageLoad(grid4, int(t0 + m));
      for (uint h = 0; h < 2u; ++h) {
        vec2 g = h == 0u ? t.xy : t.zw;
        Bilinear b = bilinear(g.x, g.y);
        int x = int(8u * rx + 2u * m + h);
        // some corner inside: x0 in [-1, Win - 1] and y0 in [-1, Hin - 1]
        if (b.cx >= -1 && b.cx < int(pc.Win) && b.cy >= -1 && b.cy < int(pc.Hin)) {
          int dx = b.cx - x, dy = b.cy - int(y);
          r = ivec4(min(r.x, dx), max(r.y, dx), min(r.z, dy), max(r.w, dy));
        }
      }
    }
  }
  box[(n * gl_NumWorkGroups.y + ty) * (pc.Wout / 8u) + rx] = r;
}
