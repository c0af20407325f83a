// The thermal camera model of calib/camera_model.hpp in GLSL, reading the parameter block the
// host writes (loss_gpu.cpp): P(0..8) R row-major, P(9..11) t, P(12..15) fx fy cx cy,
// P(16..19) k1 k2 p1 p2, P(20..23) RGB fx fy cx cy, P(24..95) dY/dxi = A0 + X.x A1 + X.y A2
// + X.z A3 (each 3x6 row-major; Y = exp(xi) X is affine in X, so is its twist Jacobian).
// Needs the macro P(i) (the block as a uniform buffer) defined before inclusion.
#ifndef CALIB_MODEL_GLSL
#define CALIB_MODEL_GLSL

vec3 calib_back_project(float x, float y, float d) {
  return d * vec3((x - P(22)) / P(20), (y - P(23)) / P(21), 1.0);
}

vec3 calib_transform(vec3 X) {
  return vec3(P(0) * X.x + P(1) * X.y + P(2) * X.z + P(9), P(3) * X.x + P(4) * X.y + P(5) * X.z + P(10),
              P(6) * X.x + P(7) * X.y + P(8) * X.z + P(11));
}

// Normalised (x, y) -> distorted (xd, yd) with d(xd, yd)/d(x, y) as D (columns: d/dx, d/dy).
vec2 calib_distort(vec2 n, out mat2 D) {
  float k1 = P(16), k2 = P(17), p1 = P(18), p2 = P(19);
  float x = n.x, y = n.y, r2 = x * x + y * y;
  float radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  float xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  float yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  float g = 2.0 * (k1 + 2.0 * k2 * r2);
  D[0][0] = radial + g * x * x + 2.0 * p1 * y + 6.0 * p2 * x;  // d xd / dx
  D[1][0] = g * x * y + 2.0 * p1 * x + 2.0 * p2 * y;           // d xd / dy
  D[0][1] = g * x * y + 2.0 * p1 * x + 2.0 * p2 * y;           // d yd / dx
  D[1][1] = radial + g * y * y + 6.0 * p1 * y + 2.0 * p2 * x;  // d yd / dy
  return vec2(xd, yd);
}

// dY/dxi[c][k] at X.
float calib_dY(vec3 X, int c, int k) {
  int o = c * 6 + k;
  return P(24 + o) + X.x * P(42 + o) + X.y * P(60 + o) + X.z * P(78 + o);
}

#endif
