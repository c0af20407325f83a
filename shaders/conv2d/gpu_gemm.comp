#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// GPU implicit GEMM, C[m][n] = sum_k A(m,k) B(k,n), for all three convolution passes (one
// define each): 64x64 block tiles staged through shared memory 16 deep, 4x4 results per
// thread. The operands are never materialised: A() and B() gather them from NCHW tensors.
//   FWD:   m = (n,p,q), n = k, k = (c,r,s): A = x window, B = w;   C -> y (+ bias)
//   DGRAD: m = (n,h,w), n = c, k = (k,r,s): A = dy where the stride divides, B = w; C -> dx
//   WGRAD: m = k, n = (c,r,s), k = (n,p,q) of split z: A = dy, B = x window; C -> partial z
#include "conv_push.glsl"
#define BM 64
#define BN 64
#define BK 16
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Op0 { float op0[]; };  // x (FWD), dy (DGRAD, WGRAD)
layout(std430, binding = 1) readonly buffer Op1 { float op1[]; };  // w (FWD, DGRAD), x (WGRAD)
layout(std430, binding = 2) readonly buffer Bias { float bias[]; };
layout(std430, binding = 3) writeonly buffer Out { float o[]; };
shared float As[BK][BM + 4];
shared float Bs[BK][BN + 4];

// x[n, c, p*sh - ph + r*dh, q*sw - pw + s*dw], zero outside; `rs` = r*S + s, `pq` = p*Q + q.
float x_window(uint n, uint c, uint rs, uint pq) {
  int h = int(pq / pc.Q) * pc.sh - pc.ph + int(rs / pc.S) * pc.dh;
  int v = int(pq % pc.Q) * pc.sw - pc.pw + int(rs % pc.S) * pc.dw;
  if (h < 0 || h >= int(pc.H) || v < 0 || v >= int(pc.W)) return 0.0;
#ifdef WGRAD
  return op1[pc.off1 + ((n * pc.C + c) * pc.H + uint(h)) * pc.W + uint(v)];
#else
  return op0[pc.off0 + ((n * pc.C + c) * pc.H + uint(h)) * pc.W + uint(v)];
#endif
}

#if defined(FWD)
#define M_TOTAL (pc.N * pc.P * pc.Q)
#define N_TOTAL pc.K
#define K_BEGIN 0u
#define K_END (pc.C * pc.R * pc.S)
float A(uint m, uint k) {
  uint pq = pc.P * pc.Q, rs = pc.R * pc.S;
  return x_window(m / pq, k / rs, k % rs, m % pq);
}
float B(uint k, uint n) { return op1[pc.off1 + n * pc.C * pc.R * pc.S + k]; }
#elif defined(DGRAD)
#define M_TOTAL (pc.N * pc.H * pc.W)
#define N_TOTAL pc.C
#define K_BEGIN 0u
#define K_END (pc.K * pc.R * pc.S)
float A(uint m, uint k) {
  uint hw = pc.H * pc.W, rs = pc.R * pc.S;
  uint n = m / hw, h = (m % hw) / pc.W, v = m % pc.W, ch = k / rs, r = (k % rs) / pc.S, s = k % pc.S;
  int pn = int(h) + pc.ph - int(r) * pc.dh, qn = int(v) + pc.pw - int(s) * pc.dw;
  if (pn < 0 || qn < 0) return 0.0;
  int p = pn / pc.sh, q = qn / pc.sw;
  if (p * pc.sh != pn || q * pc.sw != qn || p >= int(pc.P) || q >= int(pc.Q)) return 0.0;
  return op0[pc.off0 + ((n * pc.K + ch) * pc.P + uint(p)) * pc.Q + uint(q)];
}
float B(uint k, uint n) {
  uint rs = pc.R * pc.S;
  return op1[pc.off1 + ((k / rs) * pc.C + n) * rs + k % rs];
}
#else  // WGRAD
#define M_TOTAL pc.K
#define N_TOTAL (pc.C * pc.R * pc.S)
#define K_BEGIN (gl_WorkGroupID.z * pc.split_rows)
#define K_END min((gl_WorkGroupID.z + 1u) * pc.split_rows, pc.N * pc.P * pc.Q)
float A(uint m, uint k) {
  uint pq = pc.P * pc.Q;
  return op0[pc.off0 + ((k / pq) * pc.K + m) * pq + k % pq];
}
float B(uint k, uint n) {
  uint pq = pc.P * pc.Q, rs = pc.R * pc.S;
  return x_window(k / pq, n / rs, n % rs, k % pq);
}
#endif

void main() {
  uint t = gl_LocalInvocationID.x, tx = t % 16u, ty = t / 16u;
#ifdef WGRAD
  uint m0 = gl_WorkGroupID.x * BM;
#else
  // Row blocks past the device's group-count limit continue in z (large images).
  uint m0 = (gl_WorkGroupID.z * gl_NumWorkGroups.x + gl_WorkGroupID.x) * BM;
#endif
  uint n0 = gl_WorkGroupID.y * BN;
  uint mt = M_TOTAL, nt = N_TOTAL, kb = K_BEGIN, ke = K_END;
  if (m0 >= mt) return;  // the whole workgroup: no barrier is left waiting
  float acc[4][4];
  [[unroll]] for (int i = 0; i < 4; i++)
    [[unroll]] for (int j = 0; j < 4; j++) acc[i][j] = 0.0;
  for (uint k0 = kb; k0 < ke; k0 += BK) {
    [[unroll]] for (int i = 0; i < 4; i++) {
      uint e = t + uint(i) * 256u, ml = e % BM, kl = e / BM;
      uint m = m0 + ml, k = k0 + kl;
      As[kl][ml] = (m < mt && k < ke) ? A(m, k) : 0.0;
      uint nl = e % BN, kl2 = e / BN;
      uint n = n0 + nl, k2 = k0 + kl2;
      Bs[kl2][nl] = (n < nt && k2 < ke) ? B(k2, n) : 0.0;
    }
    barrier();
    [[unroll]] for (int kk = 0; kk < BK; kk++) {
      float a[4], b[4];
      [[unroll]] for (int i = 0; i < 4; i++) a[i] = As[kk][ty * 4u + uint(i)];
      [[unroll]] for (int j = 0; j < 4; j++) b[j] = Bs[kk][tx * 4u + uint(j)];
      [[unroll]] for (int i = 0; i < 4; i++)
        [[unroll]] for (int j = 0; j < 4; j++) acc[i][j] += a[i] * b[j];
    }
    barrier();
  }
  [[unroll]] for (int i = 0; i < 4; i++) {
    uint m = m0 + ty * 4u + uint(i);
    if (m >= mt) continue;
    [[unroll]] for (int j = 0; j < 4; j++) {
      uint n = n0 + tx * 4u + uint(j);
      if (n >= nt) continue;
#if defined(FWD)
      uint pq = pc.P * pc.Q;
      float b = pc.has_bias != 0u ? bias[pc.off2 + n] : 0.0;
      o[pc.off3 + ((m / pq) * pc.K + n) * pq + m % pq] = acc[i][j] + b;
#elif defined(DGRAD)
      uint hw = pc.H * pc.W;
      o[pc.off3 + ((m / hw) * pc.C + n) * hw + m % hw] = acc[i][j];
#else
      o[pc.off3 + gl_WorkGroupID.z * pc.K * nt + m * nt + n] = acc[i][j];
#endif
    }
  }
}
