// The input values of a local run (forward_runs.comp, backward_grid_runs.comp): columns x0 ..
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
#endif
