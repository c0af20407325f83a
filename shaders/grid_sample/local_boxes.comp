#version 450
#extension GL_GOOGLE_include_directive : require
// The local input-gradient path's first pre-pass (same-size grids): for each output column x
// of each tile row of TILE rows, the range of the corner displacements (dx, dy) = (x0 - x,
// y0 - y) of the samples with a corner inside the input (the others add nothing). A column with
// none stores an empty range (min > max). Groups: (Wout / 64, tile rows, N).
layout(local_size_x = 64) in;
#define TILE 16u
layout(std430, binding = 0) readonly buffer Grid { vec2 grid[]; };
layout(std430, binding = 1) writeonly buffer Boxes { ivec4 box[]; };  // (dx min, dx max, dy min, dy max)
#include "bilinear.glsl"
void main() {
  uint x = gl_GlobalInvocationID.x, ty = gl_WorkGroupID.y, n = gl_WorkGroupID.z;
  if (x >= pc.Wout) return;
  ivec4 r = ivec4(1 << 30, -(1 << 30), 1 << 30, -(1 << 30));
  uint y1 = min(ty * TILE + TILE, pc.Hout);
  for (uint y = ty * TILE; y < y1; ++y) {
    vec2 g = grid[(n * pc.Hout + y) * pc.Wout + x];
    Bilinear b = bilinear(g.x, g.y);
    // some corner inside: x0 in [-1, Win - 1] and y0 in [-1, Hin - 1]
    if (b.cx >= -1 && b.cx < int(pc.Win) && b.cy >= -1 && b.cy < int(pc.Hin)) {
      int dx = b.cx - int(x), dy = b.cy - int(y);
      r = ivec4(min(r.x, dx), max(r.y, dx), min(r.z, dy), max(r.w, dy));
    }
  }
  box[(n * gl_NumWorkGroups.y + ty) * pc.Wout + x] = r;
}
