#pragma once
// Newton-scaled variables for L-BFGS: the calibration loss has valleys (a rotation against a
// principal-point shift, tz against the focal length) whose floor rises a thousand times more
// slowly than their walls. L-BFGS starts from a scalar Hessian guess and needs many costly
// steps to learn such a shape; measuring the 14x14 Hessian once (14 more gradient
// evaluations of the objective) and optimising in variables where it is about the identity lets its first
// steps go down the valley.
#include <array>

#include "heatnet/calib/lbfgs.hpp"

namespace heatnet::calib {

// z = z0 + P w, with P = V |Lambda|^-1/2 from the eigen-decomposition of the symmetrised
// finite-difference Hessian at z0 (eigenvalue magnitudes floored at `floor_ratio` times the
// largest, so a flat or concave direction gets a long but finite scale).
struct NewtonScaling {
  ParamVec z0{};
  double f0 = 0;                         // f and its gradient at z0, measured on the way
  ParamVec g0{};
  std::array<ParamVec, kNumParams> P{};  // P[i][j]: row i (z), column j (w)
  ParamVec to_z(const ParamVec& w) const;
  ParamVec gradient_to_w(const ParamVec& g_z) const;  // P^T g
};

// The Hessian by forward differences of f's gradient with step h in every coordinate
// (kNumParams + 1 evaluations).
NewtonScaling newton_scaling(const Objective& f, const ParamVec& z0, double h, double floor_ratio = 1e-6);

// L-BFGS in the Newton-scaled variables of z0; its first step tries the whole Newton step.
// It starts from the Hessian's own evaluation at z0, so it costs kNumParams evaluations more
// than plain L-BFGS. The result is in z (evaluations include the Hessian's).
LbfgsResult minimise_newton_scaled(const Objective& f, const ParamVec& z0, double h, const LbfgsOptions& options = {});

}  // namespace heatnet::calib
