// Bilinear corners of one grid point exactly as PyTorch's grid_sampler_2d (zeros padding):
// unnormalise, floor, and the four weights nw, ne, sw, se (corner k at (x0 + k % 2, y0 + k / 2)).
#ifndef HN_GRID_BILINEAR_GLSL
#define HN_GRID_BILINEAR_GLSL
#ifndef HN_GRID_PUSH_DECLARED
layout(push_constant) uniform Push {
  uint N; uint C; uint Hin; uint Win; uint Hout; uint Wout; uint align_corners; uint count;
} pc;
#endif

float unnormalize(float coord, uint size) {
  return pc.align_corners != 0u ? ((coord + 1.0) / 2.0) * float(size - 1u)
                                : ((coord + 1.0) * float(size) - 1.0) / 2.0;
}

struct Bilinear {
  float ix, iy, x0, y0;
  int cx, cy;
  float w[4];
};

Bilinear bilinear(float gx, float gy) {
  Bilinear b;
  b.ix = unnormalize(gx, pc.Win);
  b.iy = unnormalize(gy, pc.Hin);
  b.x0 = floor(b.ix);
  b.y0 = floor(b.iy);
  b.cx = int(b.x0);
  b.cy = int(b.y0);
  float x1 = b.x0 + 1.0, y1 = b.y0 + 1.0;
  b.w[0] = (x1 - b.ix) * (y1 - b.iy);
  b.w[1] = (b.ix - b.x0) * (y1 - b.iy);
  b.w[2] = (x1 - b.ix) * (b.iy - b.y0);
  b.w[3] = (b.ix - b.x0) * (b.iy - b.y0);
  return b;
}

bool corner_inside(Bilinear b, uint k, out uint off) {
  int x = b.cx + int(k & 1u), y = b.cy + int(k >> 1u);
  off = uint(y) * pc.Win + uint(x);
  return x >= 0 && y >= 0 && x < int(pc.Win) && y < int(pc.Hin);
}
// One channel's share of a sample's grid gradient from its four corner values v (0 outside)
// and grad_out go: backward_grid.comp's eight terms in its order, so the runs kernels that
// call this keep its bits.
void add_grid_terms(Bilinear b, float v0, float v1, float v2, float v3, float go, inout float gix, inout float giy) {
  float x1 = b.x0 + 1.0, y1 = b.y0 + 1.0;
  gix -= v0 * (y1 - b.iy) * go;
  giy -= v0 * (x1 - b.ix) * go;
  gix += v1 * (y1 - b.iy) * go;
  giy -= v1 * (b.ix - b.x0) * go;
  gix -= v2 * (b.iy - b.y0) * go;
  giy += v2 * (x1 - b.ix) * go;
  gix += v3 * (b.iy - b.y0) * go;
  giy += v3 * (b.ix - b.x0) * go;
}
// d(pixel coordinate) / d(grid coordinate) along x and y.
vec2 grid_scale() {
  return pc.align_corners != 0u ? vec2(float(pc.Win - 1u), float(pc.Hin - 1u)) / 2.0
                                : vec2(float(pc.Win), float(pc.Hin)) / 2.0;
}

#endif
