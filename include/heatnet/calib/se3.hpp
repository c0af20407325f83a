#pragma once
// SE(3) for the thermal calibration: the exponential map on se(3), its inverse, and the
// Jacobian of a transformed point with respect to the twist.
//
// Conventions (shared with synth/rig.hpp): a pose T_b_a maps points of frame a to frame b,
// X_b = R X_a + t; frames are OpenCV's (x right, y down, z forward). A twist is
//   xi = [rho; phi] = [rho_x, rho_y, rho_z, phi_x, phi_y, phi_z]      (translation part first,
// as Sophus orders its tangent), and exp(xi) = [[R(phi), V(phi) rho], [0, 1]] with
//   R = I + A phi^ + B phi^2,  V = I + B phi^ + C phi^2,
//   A = sin(th)/th, B = (1 - cos th)/th^2, C = (th - sin th)/th^3, th = |phi|,
// and phi^ the cross-product matrix. Below th = 0.3 the coefficients (and their derivatives)
// are evaluated from their Taylor series, so the map is accurate to rounding at and near 0.
//
// The paper's small-angle form is the first-order expansion exp(xi) ~ I + xi^, i.e.
// R = I + phi^ (not a rotation), t = rho: ExpForm::SmallAngle.
#include <array>
#include <glm/glm.hpp>

#include "heatnet/synth/rig.hpp"

namespace heatnet::calib {

using Vec6 = std::array<double, 6>;
// A rigid transform X_b = R X_a + t; composition `a * b` is "a after b", `inverse()`.
using Pose = synth::Pose;
// Row-major 3x6: d(point) / d(xi).
using Mat36 = std::array<std::array<double, 6>, 3>;

enum class ExpForm { Full, SmallAngle };

glm::dmat3 hat(glm::dvec3 v);  // v^ with v^ w = v x w

// so(3) -> SO(3) (Rodrigues, Taylor branch near 0) and its inverse, th in [0, pi].
glm::dmat3 exp_so3(glm::dvec3 phi);
glm::dvec3 log_so3(const glm::dmat3& R);

// se(3) -> SE(3). SmallAngle gives R = I + phi^, t = rho.
Pose exp_se3(const Vec6& xi, ExpForm form = ExpForm::Full);
// SE(3) -> se(3), the inverse of exp_se3(Full) for rotation angles in [0, pi]. R must be a
// rotation (orthonormal, det +1) to rounding.
Vec6 log_se3(const Pose& T);

// Y = exp(xi) X, and optionally dY/dxi (3x6) at this xi (any xi, not only 0): the exact
// derivative of the closed form above (for SmallAngle: [I, -X^]).
glm::dvec3 transform(const Vec6& xi, glm::dvec3 X, Mat36* dY_dxi = nullptr, ExpForm form = ExpForm::Full);

// 4x4 homogeneous matrix, row-major ([row][col]), as CALIB.json stores it.
using Mat4 = std::array<std::array<double, 4>, 4>;
Mat4 to_matrix(const Pose& T);
Pose from_matrix(const Mat4& m);

}  // namespace heatnet::calib
