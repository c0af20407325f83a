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
#endif
