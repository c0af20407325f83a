#include "heatnet/calib/se3.hpp"

#include <cmath>

namespace heatnet::calib {

namespace {

// The coefficients of exp and their derivatives with respect to th, divided by th:
// A = sin th / th, B = (1 - cos th) / th^2, C = (th - sin th) / th^3, dX = X'(th) / th.
struct Coeffs {
  double A, B, C, dA, dB, dC;
};

// Below this angle the closed forms lose digits to cancellation (dC worst: ~1e-13 relative at
// 0.3); the series, to th^10, are then exact to rounding (the first term left out is < 1e-16).
constexpr double kTaylorBelow = 0.3;

Coeffs coeffs(double th) {
  Coeffs k;
  if (th < kTaylorBelow) {
    const double t = th * th;
    // Horner forms of sum (-1)^k th^2k / (2k+1)!, (2k+2)!, (2k+3)! and their (1/th) d/dth.
    k.A = 1 + t * (-1.0 / 6 + t * (1.0 / 120 + t * (-1.0 / 5040 + t * (1.0 / 362880 + t * (-1.0 / 39916800)))));
    k.B = 0.5 + t * (-1.0 / 24 + t * (1.0 / 720 + t * (-1.0 / 40320 + t * (1.0 / 3628800 + t * (-1.0 / 479001600)))));
    k.C = 1.0 / 6 + t * (-1.0 / 120 + t * (1.0 / 5040 + t * (-1.0 / 362880 + t * (1.0 / 39916800 + t * (-1.0 / 6227020800)))));
    k.dA = -1.0 / 3 + t * (1.0 / 30 + t * (-1.0 / 840 + t * (1.0 / 45360 + t * (-1.0 / 3991680))));
    k.dB = -1.0 / 12 + t * (1.0 / 180 + t * (-1.0 / 6720 + t * (1.0 / 453600 + t * (-1.0 / 47900160))));
    k.dC = -1.0 / 60 + t * (1.0 / 1260 + t * (-1.0 / 60480 + t * (1.0 / 4989600 + t * (-1.0 / 622702080))));
    return k;
  }
  const double s = std::sin(th), c = std::cos(th), h = std::sin(th / 2);
  const double one_minus_c = 2 * h * h, t2 = th * th, t3 = t2 * th, t4 = t2 * t2, t5 = t4 * th;
  k.A = s / th;
  k.B = one_minus_c / t2;
  k.C = (th - s) / t3;
  k.dA = (th * c - s) / t3;
  k.dB = (th * s - 2 * one_minus_c) / t4;
  k.dC = one_minus_c / t4 - 3 * (th - s) / t5;
  return k;
}

glm::dvec3 vee_skew(const glm::dmat3& R) {  // vee((R - R^T) / 2); R(r, c) = R[c][r]
  return 0.5 * glm::dvec3(R[1][2] - R[2][1], R[2][0] - R[0][2], R[0][1] - R[1][0]);
}

glm::dmat3 V_of(glm::dvec3 phi) {
  Coeffs k = coeffs(glm::length(phi));
  glm::dmat3 P = hat(phi);
  return glm::dmat3(1.0) + k.B * P + k.C * (P * P);
}

}  // namespace

glm::dmat3 hat(glm::dvec3 v) {
  // Columns of [[0, -z, y], [z, 0, -x], [-y, x, 0]].
  return glm::dmat3(glm::dvec3(0, v.z, -v.y), glm::dvec3(-v.z, 0, v.x), glm::dvec3(v.y, -v.x, 0));
}

glm::dmat3 exp_so3(glm::dvec3 phi) {
  Coeffs k = coeffs(glm::length(phi));
  glm::dmat3 P = hat(phi);
  return glm::dmat3(1.0) + k.A * P + k.B * (P * P);
}

glm::dvec3 log_so3(const glm::dmat3& R) {
  const glm::dvec3 s = vee_skew(R);  // sin(th) * axis
  const double c = 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1);
  const double sn = glm::length(s);
  const double th = std::atan2(sn, c);
  if (c > -0.9) {
    // th / sin th has no cancellation (atan2 keeps th accurate); its series only avoids 0 / 0
    // (below 1e-3 the first term left out is < 1e-20).
    double f;
    if (th < 1e-3) {
      double t = th * th;
      f = 1 + t * (1.0 / 6 + t * (7.0 / 360));
    } else {
      f = th / sn;
    }
    return f * s;
  }
  // Near pi sin th -> 0: take the axis from the symmetric part, (R + R^T)/2 = c I + (1 - c) a a^T.
  glm::dmat3 S = 0.5 * (R + glm::transpose(R));
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (S[i][i] > S[k][k]) k = i;
  glm::dvec3 col = S[k];  // column k of S - c I = (1 - c) a a_k
  col[k] -= c;
  glm::dvec3 a = col / std::sqrt(std::max(col[k] * (1 - c), 1e-300));
  a = glm::normalize(a);
  if (glm::dot(a, s) < 0) a = -a;
  return th * a;
}

Pose exp_se3(const Vec6& xi, ExpForm form) {
  glm::dvec3 rho(xi[0], xi[1], xi[2]), phi(xi[3], xi[4], xi[5]);
  Pose T;
  if (form == ExpForm::SmallAngle) {
    T.R = glm::dmat3(1.0) + hat(phi);
    T.t = rho;
    return T;
  }
  T.R = exp_so3(phi);
  T.t = V_of(phi) * rho;
  return T;
}

Vec6 log_se3(const Pose& T) {
  glm::dvec3 phi = log_so3(T.R);
  glm::dvec3 rho = glm::inverse(V_of(phi)) * T.t;
  return {rho.x, rho.y, rho.z, phi.x, phi.y, phi.z};
}

glm::dvec3 transform(const Vec6& xi, glm::dvec3 X, Mat36* J, ExpForm form) {
  const glm::dvec3 rho(xi[0], xi[1], xi[2]), w(xi[3], xi[4], xi[5]);
  if (form == ExpForm::SmallAngle) {
    glm::dvec3 Y = X + glm::cross(w, X) + rho;
    if (J) {
      glm::dmat3 D = -hat(X);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          (*J)[r][c] = r == c ? 1.0 : 0.0;
          (*J)[r][3 + c] = D[c][r];
        }
    }
    return Y;
  }
  const Coeffs k = coeffs(glm::length(w));
  const glm::dvec3 wX = glm::cross(w, X), wwX = glm::cross(w, wX);
  const glm::dvec3 wr = glm::cross(w, rho), wwr = glm::cross(w, wr);
  // R X = X + A w x X + B w x (w x X);  V rho = rho + B w x rho + C w x (w x rho).
  const glm::dvec3 Y = X + k.A * wX + k.B * wwX + rho + k.B * wr + k.C * wwr;
  if (J) {
    const glm::dmat3 I(1.0);
    // d/dw (w x v) = -v^;  d/dw (w x (w x v)) = (w.v) I + w v^T - 2 v w^T;
    // d/dw f(th) = f'(th)/th w^T.  glm::outerProduct(c, r) = c r^T.
    auto ww = [&](glm::dvec3 v) { return glm::dot(w, v) * I + glm::outerProduct(w, v) - 2.0 * glm::outerProduct(v, w); };
    const glm::dmat3 dphi = glm::outerProduct(k.dA * wX + k.dB * wwX + k.dB * wr + k.dC * wwr, w) -
                            k.A * hat(X) + k.B * ww(X) - k.B * hat(rho) + k.C * ww(rho);
    const glm::dmat3 P = hat(w);
    const glm::dmat3 drho = I + k.B * P + k.C * (P * P);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        (*J)[r][c] = drho[c][r];
        (*J)[r][3 + c] = dphi[c][r];
      }
  }
  return Y;
}

Mat4 to_matrix(const Pose& T) {
  Mat4 m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[r][c] = T.R[c][r];
    m[r][3] = T.t[r];
  }
  m[3] = {0, 0, 0, 1};
  return m;
}

Pose from_matrix(const Mat4& m) {
  Pose T;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.R[c][r] = m[r][c];
    T.t[r] = m[r][3];
  }
  return T;
}

}  // namespace heatnet::calib
