// se3: exp/log against an independent matrix-exponential series and OpenCV's Rodrigues, round
// trips (near 0, across the Taylor switch, near pi), the transformed point's Jacobian against
// central differences at non-zero twists, and the small-angle form's second-order agreement.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

#include "heatnet/calib/opencv_bridge.hpp"
#include "heatnet/calib/se3.hpp"

using namespace heatnet::calib;

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec6 twist(std::mt19937_64& g, double max_angle, double max_t = 0.5) {
  std::uniform_real_distribution<double> u(-1, 1), a(0, max_angle);
  glm::dvec3 axis;
  do axis = {u(g), u(g), u(g)};
  while (glm::length(axis) < 0.1 || glm::length(axis) > 1);
  glm::dvec3 phi = glm::normalize(axis) * a(g);
  return {max_t * u(g), max_t * u(g), max_t * u(g), phi.x, phi.y, phi.z};
}

// exp of the 4x4 matrix [[phi^, rho], [0, 0]] by its power series (no closed form involved).
Mat4 series_exp(const Vec6& xi) {
  glm::dmat3 P = hat({xi[3], xi[4], xi[5]});
  double A[4][4] = {};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) A[r][c] = P[c][r];
    A[r][3] = xi[r];
  }
  double S[4][4] = {}, term[4][4] = {};
  for (int i = 0; i < 4; ++i) S[i][i] = term[i][i] = 1;
  for (int n = 1; n < 60; ++n) {
    double next[4][4] = {};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k) next[r][c] += term[r][k] * A[k][c] / n;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) S[r][c] += (term[r][c] = next[r][c]);
  }
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = S[r][c];
  return m;
}

double max_diff(const Mat4& a, const Mat4& b) {
  double d = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(a[r][c] - b[r][c]));
  return d;
}

double max_diff(const Vec6& a, const Vec6& b) {
  double d = 0;
  for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("se3: exp equals the matrix exponential series and OpenCV Rodrigues") {
  std::mt19937_64 g(7);
  for (double max_angle : {1e-9, 1e-4, 0.05, 0.29, 0.31, 1.0, 3.0}) {
    for (int i = 0; i < 20; ++i) {
      Vec6 xi = twist(g, max_angle);
      Pose T = exp_se3(xi);
      INFO("angle " << glm::length(glm::dvec3(xi[3], xi[4], xi[5])));
      CHECK(max_diff(to_matrix(T), series_exp(xi)) < 1e-13);
      glm::dmat3 Rcv = rodrigues_opencv({xi[3], xi[4], xi[5]});
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) CHECK(std::abs(T.R[c][r] - Rcv[c][r]) < 1e-14);
      glm::dmat3 E = glm::transpose(T.R) * T.R;
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) CHECK(std::abs(E[c][r] - (r == c ? 1.0 : 0.0)) < 1e-14);
      CHECK(std::abs(glm::determinant(T.R) - 1) < 1e-14);
    }
  }
  // Exactly zero: identity.
  CHECK(max_diff(to_matrix(exp_se3({0, 0, 0, 0, 0, 0})), to_matrix(Pose{})) == 0);
}

TEST_CASE("se3: log inverts exp (0, tiny, the Taylor switch, general, near pi)") {
  std::mt19937_64 g(11);
  for (double max_angle : {0.0, 1e-12, 1e-6, 1e-3, 0.2999, 0.3001, 1.0, 2.5, kPi - 1e-3}) {
    for (int i = 0; i < 20; ++i) {
      Vec6 xi = twist(g, max_angle);
      if (max_angle == 0.0) xi[3] = xi[4] = xi[5] = 0;
      INFO("angle " << glm::length(glm::dvec3(xi[3], xi[4], xi[5])));
      CHECK(max_diff(log_se3(exp_se3(xi)), xi) < 1e-12);
    }
  }
  // At and near pi the twist is ambiguous (phi and -phi): check exp(log(T)) == T.
  for (double th : {kPi - 1e-7, kPi - 1e-10, kPi}) {
    for (int i = 0; i < 10; ++i) {
      Vec6 xi = twist(g, 1.0);
      glm::dvec3 phi = glm::normalize(glm::dvec3(xi[3], xi[4], xi[5])) * th;
      xi[3] = phi.x, xi[4] = phi.y, xi[5] = phi.z;
      Pose T = exp_se3(xi);
      INFO("angle " << th);
      CHECK(max_diff(to_matrix(exp_se3(log_se3(T))), to_matrix(T)) < 1e-12);
    }
  }
  // Composition: exp(a) * exp(b) is a rigid transform that log/exp reproduces; inverse undoes.
  for (int i = 0; i < 20; ++i) {
    Pose a = exp_se3(twist(g, 2.0)), b = exp_se3(twist(g, 2.0));
    Pose ab = a * b;
    glm::dvec3 X(0.3, -1.2, 4.0);
    CHECK(glm::length(ab.apply(X) - a.apply(b.apply(X))) < 1e-14);
    CHECK(max_diff(to_matrix(exp_se3(log_se3(ab))), to_matrix(ab)) < 1e-12);
    CHECK(max_diff(to_matrix(ab * ab.inverse()), to_matrix(Pose{})) < 1e-14);
  }
}

TEST_CASE("se3: Jacobian of exp(xi) X equals central differences at non-zero twists") {
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> u(-3, 3);
  for (ExpForm form : {ExpForm::Full, ExpForm::SmallAngle}) {
    for (double max_angle : {1e-7, 0.1, 0.2999, 0.3001, 1.0, 2.0, 3.0}) {
      for (int i = 0; i < 10; ++i) {
        Vec6 xi = twist(g, max_angle);
        glm::dvec3 X(u(g), u(g), u(g) + 5);
        Mat36 J;
        glm::dvec3 Y = transform(xi, X, &J, form);
        Pose T = exp_se3(xi, form);
        CHECK(glm::length(Y - T.apply(X)) < 1e-13 * (1 + glm::length(Y)));
        const double h = 1e-6;
        for (int k = 0; k < 6; ++k) {
          Vec6 a = xi, b = xi;
          a[k] += h;
          b[k] -= h;
          glm::dvec3 fd = (transform(a, X, nullptr, form) - transform(b, X, nullptr, form)) / (2 * h);
          for (int r = 0; r < 3; ++r) {
            INFO("form " << int(form) << " angle " << max_angle << " row " << r << " col " << k);
            CHECK(std::abs(J[r][k] - fd[r]) < 1e-8 * (1 + std::abs(fd[r])));
          }
        }
      }
    }
  }
}

TEST_CASE("se3: the small-angle form agrees with the full exp to second order") {
  std::mt19937_64 g(17);
  for (int i = 0; i < 10; ++i) {
    Vec6 xi = twist(g, 1.0, 1.0);
    // exp(e xi) = I + e xi^ + e^2 (xi^)^2 / 2 + O(e^3): the difference small - full is
    // -e^2 (xi^)^2 / 2 + O(e^3).
    glm::dmat3 P = hat({xi[3], xi[4], xi[5]});
    glm::dmat3 P2 = P * P;
    glm::dvec3 Pr = P * glm::dvec3(xi[0], xi[1], xi[2]);
    for (double e : {1e-1, 1e-2, 1e-3}) {
      Vec6 s = xi;
      for (double& v : s) v *= e;
      Mat4 full = to_matrix(exp_se3(s)), small = to_matrix(exp_se3(s, ExpForm::SmallAngle));
      double resid = 0, diff = 0;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          double d = small[r][c] - full[r][c];
          diff = std::max(diff, std::abs(d));
          resid = std::max(resid, std::abs(d + e * e * P2[c][r] / 2));
        }
        double d = small[r][3] - full[r][3];
        diff = std::max(diff, std::abs(d));
        resid = std::max(resid, std::abs(d + e * e * Pr[r] / 2));
      }
      INFO("e " << e);
      CHECK(resid < 5 * e * e * e);  // the second-order term is exactly -(xi^)^2 / 2
      CHECK(diff < 5 * e * e);       // so the forms agree to first order
    }
  }
}

TEST_CASE("se3: at xi = 0 both forms have the Jacobian [I, -X^]") {
  const glm::dvec3 X(0.7, -0.4, 6.0);
  const glm::dmat3 Xh = hat(X);
  for (ExpForm form : {ExpForm::Full, ExpForm::SmallAngle}) {
    Mat36 J;
    glm::dvec3 Y = transform({0, 0, 0, 0, 0, 0}, X, &J, form);
    CHECK(Y == X);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        CHECK(J[r][c] == (r == c ? 1.0 : 0.0));
        CHECK(J[r][3 + c] == -Xh[c][r]);
      }
  }
}

TEST_CASE("se3: the OpenCV bridge refuses the small-angle form") {
  ThermalParams p = initial_guess(13.0, 0.017, 640, 512);
  p.form = ExpForm::SmallAngle;
  CHECK_THROWS_AS(project_points_opencv(p, {{0, 0, 5}}), std::invalid_argument);
}
