#version 450
#extension GL_GOOGLE_include_directive : require
// Calibration loss, step 1: every RGB pixel with depth goes into the thermal image; the
// normalised thermal image is sampled there bilinearly (integer coordinates are pixel centres)
// with the sampler's coordinate gradient. Mask plane: 1 sampled, 0.5 depth but outside or
// behind the thermal camera, 0 no depth; S = 0 where not sampled.
// -DROWS: the fast layout (calib_rows.glsl), inputs read through storage texel buffers.
#include "hn_index.glsl"
#ifdef ROWS
layout(local_size_x = 64) in;
layout(r32f, binding = 0) readonly uniform imageBuffer depth_img;
layout(r32f, binding = 1) readonly uniform imageBuffer th_img;
#define DEPTH(i) imageLoad(depth_img, int(i)).x
#define TH(i) imageLoad(th_img, int(i)).x
#else
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Depth { float depth[]; };
layout(std430, binding = 1) readonly buffer Thermal { float th[]; };
#define DEPTH(i) depth[i]
#define TH(i) th[i]
#endif
layout(std140, binding = 2) uniform Params { vec4 P4[24]; };
#define P(i) P4[(i) >> 2][(i) & 3]
layout(std430, binding = 3) writeonly buffer Out { float o[]; };  // 4 planes: S, Su, Sv, M0
layout(push_constant) uniform Push { uint W; uint H; uint Wt; uint Ht; uint count; } pc;
#include "calib_model.glsl"
#include "calib_rows.glsl"

void main() {
#ifdef ROWS
  CALIB_ROW_PIXEL(x, y, b, i);
#else
  uint i = hn_global_index();
  if (i >= pc.count) return;
  uint x = i % pc.W, y = (i / pc.W) % pc.H, b = i / (pc.W * pc.H);
#endif
  float S = 0.0, Su = 0.0, Sv = 0.0, M = 0.0;
  float d = DEPTH(i);
  if (d > 0.0) {
    M = 0.5;
    vec3 Y = calib_transform(calib_back_project(float(x), float(y), d));
    if (Y.z > 1e-6) {
      mat2 D;
      vec2 xd = calib_distort(Y.xy / Y.z, D);
      float u = P(12) * xd.x + P(14), v = P(13) * xd.y + P(15);
      float wmax = float(pc.Wt - 1u), hmax = float(pc.Ht - 1u);
      if (u >= 0.0 && u <= wmax && v >= 0.0 && v <= hmax) {
        int x0 = min(int(floor(u)), int(pc.Wt) - 1), y0 = min(int(floor(v)), int(pc.Ht) - 1);
        int x1 = min(x0 + 1, int(pc.Wt) - 1), y1 = min(y0 + 1, int(pc.Ht) - 1);
        float ax = u - float(x0), ay = v - float(y0);
        uint base = b * pc.Wt * pc.Ht;
        float t00 = TH(base + uint(y0) * pc.Wt + uint(x0)), t10 = TH(base + uint(y0) * pc.Wt + uint(x1));
        float t01 = TH(base + uint(y1) * pc.Wt + uint(x0)), t11 = TH(base + uint(y1) * pc.Wt + uint(x1));
        S = (1.0 - ay) * ((1.0 - ax) * t00 + ax * t10) + ay * ((1.0 - ax) * t01 + ax * t11);
        Su = (1.0 - ay) * (t10 - t00) + ay * (t11 - t01);
        Sv = (1.0 - ax) * (t01 - t00) + ax * (t11 - t10);
        M = 1.0;
      }
    }
  }
  o[i] = S;
  o[pc.count + i] = Su;
  o[2u * pc.count + i] = Sv;
  o[3u * pc.count + i] = M;
}
