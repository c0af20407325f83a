#version 450
#extension GL_GOOGLE_include_directive : require
// Calibration loss, backward: from dL/dE (the blur's adjoint, done before), dL/dS at each
// sampled pixel through the central differences, then through the sampler's coordinate
// gradient and the 2x14 projection Jacobian to the 14 parameters. Each workgroup folds its
// WG * ITEMS pixels' 14 values in a fixed shared-memory tree into one row of `partial` (no
// atomics). One invocation per ITEMS pixels: the host dispatches ceil(count / ITEMS).
// -DROWS: a workgroup covers WG columns of ITEMS image rows (dispatch {ceil(W / WG),
// ceil(images * H / ITEMS), 1}), so no lane divides (calib_rows.glsl says why), and the
// inputs are read through storage texel buffers (one vector gather on llvmpipe).
#include "hn_index.glsl"
#define WG 128
#define NP 14
#define ITEMS 32
layout(local_size_x = WG) in;
#ifdef ROWS
layout(r32f, binding = 0) readonly uniform imageBuffer depth_img;
layout(r32f, binding = 1) readonly uniform imageBuffer s_img;  // S, Su, Sv, M0
layout(r32f, binding = 2) readonly uniform imageBuffer ge_img;
layout(r32f, binding = 3) readonly uniform imageBuffer c_img;  // cx, cy
#define DEPTH(i) imageLoad(depth_img, int(i)).x
#define SMP(i) imageLoad(s_img, int(i)).x
#define GE(i) imageLoad(ge_img, int(i)).x
#define CC(i) imageLoad(c_img, int(i)).x
#else
layout(std430, binding = 0) readonly buffer Depth { float depth[]; };
layout(std430, binding = 1) readonly buffer Sampled { float s[]; };  // S, Su, Sv, M0
layout(std430, binding = 2) readonly buffer GradE { float ge[]; };
layout(std430, binding = 3) readonly buffer C { float c[]; };        // cx, cy
#define DEPTH(i) depth[i]
#define SMP(i) s[i]
#define GE(i) ge[i]
#define CC(i) c[i]
#endif
layout(std140, binding = 4) uniform Params { vec4 P4[24]; };
#define P(i) P4[(i) >> 2][(i) & 3]
layout(std430, binding = 5) writeonly buffer Partial { float partial[]; };
layout(push_constant) uniform Push { uint W; uint H; uint count; float scale; } pc;
#include "calib_model.glsl"
shared float part[NP * WG];

// Adds pixel i's (column x, row y of its image) 14 parameter gradients to g.
void accumulate(uint i, uint x, uint y, inout float g[NP]) {
  if (i >= pc.count || SMP(3u * pc.count + i) != 1.0) return;
  uint n = pc.count;
  float dS = 0.0;
  if (x > 0u) dS += 0.5 * GE(i - 1u) * CC(i - 1u);
  if (x + 1u < pc.W) dS -= 0.5 * GE(i + 1u) * CC(i + 1u);
  if (y > 0u) dS += 0.5 * GE(i - pc.W) * CC(n + i - pc.W);
  if (y + 1u < pc.H) dS -= 0.5 * GE(i + pc.W) * CC(n + i + pc.W);
  dS *= pc.scale;
  if (dS == 0.0) return;
  vec3 X = calib_back_project(float(x), float(y), DEPTH(i));
  vec3 Y = calib_transform(X);
  float iz = 1.0 / Y.z;
  vec2 xn = Y.xy * iz;
  mat2 D;
  vec2 xd = calib_distort(xn, D);
  float fx = P(12), fy = P(13);
  vec2 w = dS * vec2(SMP(n + i), SMP(2u * n + i));  // dL/d(u, v)
  // dL/d(xd, yd) = w diag(fx, fy); dL/d(x, y) = that D; dL/dY through the division by z.
  vec2 wn = vec2(w.x * fx * D[0][0] + w.y * fy * D[0][1], w.x * fx * D[1][0] + w.y * fy * D[1][1]);
  vec3 wy = vec3(wn.x * iz, wn.y * iz, -(wn.x * xn.x + wn.y * xn.y) * iz);
  for (int k = 0; k < 6; ++k) g[k] += wy.x * calib_dY(X, 0, k) + wy.y * calib_dY(X, 1, k) + wy.z * calib_dY(X, 2, k);
  float px = xn.x, py = xn.y, r2 = px * px + py * py;
  g[6] += w.x * xd.x;
  g[7] += w.y * xd.y;
  g[8] += w.x;
  g[9] += w.y;
  g[10] += w.x * fx * px * r2 + w.y * fy * py * r2;
  g[11] += (w.x * fx * px + w.y * fy * py) * r2 * r2;
  g[12] += w.x * fx * 2.0 * px * py + w.y * fy * (r2 + 2.0 * py * py);
  g[13] += w.x * fx * (r2 + 2.0 * px * px) + w.y * fy * 2.0 * px * py;
}

void main() {
  uint lid = gl_LocalInvocationID.x;
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  float g[NP];
  for (int k = 0; k < NP; ++k) g[k] = 0.0;
  // ITEMS pixels a lane (strided by WG) so the tree below runs once per WG * ITEMS pixels.
#ifdef ROWS
  const uint x = gl_WorkGroupID.x * WG + lid, rows = pc.count / pc.W;
  if (x < pc.W)
    for (uint j = 0u; j < ITEMS; ++j) {
      const uint row = gl_WorkGroupID.y * ITEMS + j;  // the same for every lane
      if (row < rows) accumulate(row * pc.W + x, x, row % pc.H, g);
    }
#else
  for (uint j = 0u; j < ITEMS; ++j) {
    const uint i = group * (WG * ITEMS) + j * WG + lid;
    accumulate(i, i % pc.W, (i / pc.W) % pc.H, g);
  }
#endif
  for (int k = 0; k < NP; ++k) part[uint(k) * WG + lid] = g[k];
  barrier();
  for (uint st = WG / 2u; st > 0u; st >>= 1) {
    if (lid < st)
      for (uint k = 0u; k < NP; ++k) part[k * WG + lid] += part[k * WG + lid + st];
    barrier();
  }
  if (lid < NP) partial[group * NP + lid] = part[lid * WG];
}
