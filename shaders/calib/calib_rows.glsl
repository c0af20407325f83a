// The fast layout of the per-pixel calibration kernels (-DROWS): the host dispatches
// {ceil(W / local_size_x), images * H, 1} workgroups, so a lane's column comes from its
// invocation id and its image row from the workgroup: the row and image are the same for
// every lane, and no lane divides (llvmpipe runs a per-lane integer division as one scalar
// division per lane; the flat layout paid two or three per pixel).
#ifndef CALIB_ROWS_GLSL
#define CALIB_ROWS_GLSL
#define CALIB_ROW_PIXEL(x, y, b, i)                                      \
  uint x = gl_GlobalInvocationID.x, row_ = gl_WorkGroupID.y;           \
  if (x >= pc.W) return;                                                \
  uint y = row_ % pc.H, b = row_ / pc.H, i = row_ * pc.W + x
#endif
