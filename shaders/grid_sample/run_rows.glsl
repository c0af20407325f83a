// A run of OUTS outputs of a row (forward_runs.comp, backward_grid_runs.comp): its samples
// (load_run) and, for a local run, its input values: columns x0 ..
// x0 + OUTS of two rows, each row read as TEXELS aligned vec4 texels of src4 from texel row0 /
// row1 (x0's), the columns picked by selects on r = x0 % 4 (not an index: llvmpipe would
// spill the array).
#ifndef HN_GRID_RUN_ROWS_GLSL
#define HN_GRID_RUN_ROWS_GLSL
#define TEXELS (OUTS / 4 + 1)  // vec4s a row: x0 % 4 + OUTS + 1 <= 4 * TEXELS values

void run_rows(uint row0, uint row1, uint r, out float top[OUTS + 1], out float bot[OUTS + 1]) {
  float t[4 * TEXELS], u[4 * TEXELS];
  for (uint m = 0; m < TEXELS; ++m) {
    vec4 a = imageLoad(src4, int(row0 + m)), d = imageLoad(src4, int(row1 + m));
    for (uint e = 0; e < 4u; ++e) {
      t[4u * m + e] = a[e];
      u[4u * m + e] = d[e];
    }
  }
  float th[OUTS + 2], uh[OUTS + 2];  // by r & 2, then r & 1
  for (uint k = 0; k < OUTS + 2u; ++k) {
    th[k] = (r & 2u) != 0u ? t[k + 2u] : t[k];
    uh[k] = (r & 2u) != 0u ? u[k + 2u] : u[k];
  }
  for (uint m = 0; m <= OUTS; ++m) {
    top[m] = (r & 1u) != 0u ? th[m + 1u] : th[m];
    bot[m] = (r & 1u) != 0u ? uh[m + 1u] : uh[m];
  }
}
// The OUTS samples of the run at grid texel g0 (two points a texel of grid4), and whether the
// run is local: its corners are columns x0 .. x0 + OUTS of rows y0 and y0 + 1, all inside.
bool load_run(uint g0, out Bilinear b[OUTS]) {
  for (uint j = 0; j < OUTS; j += 2u) {
    vec4 g = imageLoad(grid4, int(g0 + j / 2u));
    b[j] = bilinear(g.x, g.y);
    b[j + 1u] = bilinear(g.z, g.w);
  }
  int x0 = b[0].cx, y0 = b[0].cy;
  bool local = x0 >= 0 && y0 >= 0 && x0 + OUTS < int(pc.Win) && y0 + 1 < int(pc.Hin);
  for (uint j = 1; j < OUTS; ++j) local = local && b[j].cx == x0 + int(j) && b[j].cy == y0;
  return local;
}
#endif
