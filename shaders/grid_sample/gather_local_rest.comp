#version 450
#extension GL_GOOGLE_include_directive : require
// gather_local.comp's runs whose tile window holds several displacements (listed there), 8
// input pixels of a row each: the run loops over its window's samples in ascending p, each
// adding to the one or two pixels its corners reach, so each pixel sums in the sorted gather's
// order (the same bits). Each invocation takes every stride-th listed run.
#include "hn_index.glsl"
layout(local_size_x = 64) in;
layout(rgba32f, binding = 0) readonly uniform imageBuffer gout4;  // four floats a texel
layout(rgba32f, binding = 1) readonly uniform imageBuffer grid4;  // two grid points a texel
layout(std430, binding = 2) readonly buffer Window { ivec4 window[]; };
layout(std430, binding = 3) writeonly buffer Out { vec4 gin4[]; };
layout(std430, binding = 4) readonly buffer Rest { uint far_flag; uint rest_count; uint rest[]; };
layout(push_constant) uniform Push {
  uint N; uint C; uint Hin; uint Win; uint Hout; uint Wout; uint align_corners; uint count;
  uint tiles_x; uint tiles_y;
} pc;
#define HN_GRID_PUSH_DECLARED
#include "bilinear.glsl"
#define TILE 16u

void main() {
  uint stride = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_WorkGroupSize.x;
  int W = int(pc.Win), H = int(pc.Hin), hw = H * W;
  for (uint l = hn_global_index(); l < rest_count; l += stride) {
    uint run = rest[l], row = run / (pc.Win / 8u), n = row / pc.Hin, qy = row - n * pc.Hin;
    int qx0 = 8 * int(run % (pc.Win / 8u));
    ivec4 win = window[(n * pc.tiles_y + qy / TILE) * pc.tiles_x + uint(qx0) / TILE];
    uint out0 = (n * pc.C * uint(hw) + qy * uint(W) + uint(qx0)) / 4u;
    // The run's window: samples whose corner columns reach qx0 .. qx0 + 7 and rows reach qy.
    int ya = max(int(qy) - 1 - win.w, 0), yb = min(int(qy) - win.z, H - 1);
    int xa = max(qx0 - 1 - win.y, 0), xb = min(qx0 + 7 - win.x, W - 1);
    int cols = max(xb - xa + 1, 0), count = cols * max(yb - ya + 1, 0);
    for (uint c = 0; c < pc.C; ++c) {
      float v[8] = float[8](0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
      for (int e = 0; e < count; ++e) {  // row-major: ascending p
        int py = ya + e / cols, px = xa + e % cols, p = py * W + px;
        vec4 t = imageLoad(grid4, (int(n) * hw + p) >> 1);
        vec2 g = (p & 1) != 0 ? t.zw : t.xy;
        Bilinear b = bilinear(g.x, g.y);
        int ky = int(qy) - b.cy, jl = b.cx - qx0;  // its left corners are pixel jl, its right ones jl + 1
        if (ky < 0 || ky > 1) continue;
        int f = int(n * pc.C + c) * hw + p;
        float go = imageLoad(gout4, f >> 2)[f & 3];
        float wa = b.w[2 * ky] * go, wb = b.w[2 * ky + 1] * go;
        for (int j = 0; j < 8; ++j) {
          v[j] = j == jl ? v[j] + wa : v[j];
          v[j] = j == jl + 1 ? v[j] + wb : v[j];
        }
      }
      gin4[out0 + c * uint(hw / 4)] = vec4(v[0], v[1], v[2], v[3]);
      gin4[out0 + c * uint(hw / 4) + 1u] = vec4(v[4], v[5], v[6], v[7]);
    }
 
  }
}
