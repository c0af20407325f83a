// Newton-scaled variables (calib/curvature.hpp): forward-difference Hessian, symmetrised and
// eigen-decomposed with Eigen (14x14, on the host in double).
#include "heatnet/calib/curvature.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

namespace heatnet::calib {

ParamVec NewtonScaling::to_z(const ParamVec& w) const {
  ParamVec z = z0;
  for (size_t i = 0; i < z.size(); ++i)
    for (size_t j = 0; j < w.size(); ++j) z[i] += P[i][j] * w[j];
  return z;
}

ParamVec NewtonScaling::gradient_to_w(const ParamVec& g) const {
  ParamVec gw{};
  for (size_t j = 0; j < gw.size(); ++j)
    for (size_t i = 0; i < g.size(); ++i) gw[j] += P[i][j] * g[i];
  return gw;
}

NewtonScaling newton_scaling(const Objective& f, const ParamVec& z0, double h, double floor_ratio) {
  constexpr int n = kNumParams;
  NewtonScaling ns;
  ns.z0 = z0;
  ns.f0 = f(z0, ns.g0);
  const ParamVec& g0 = ns.g0;
  Eigen::Matrix<double, n, n> H;
  for (int j = 0; j < n; ++j) {
    ParamVec z = z0, g{};
    z[size_t(j)] += h;
    f(z, g);
    for (int i = 0; i < n; ++i) H(i, j) = (g[size_t(i)] - g0[size_t(i)]) / h;
  }
  const Eigen::Matrix<double, n, n> S = 0.5 * (H + H.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, n, n>> eig(S);
  const double top = eig.eigenvalues().cwiseAbs().maxCoeff();
  for (int j = 0; j < n; ++j) {
    const double lambda = std::max(std::abs(eig.eigenvalues()(j)), floor_ratio * top);
    const double scale = lambda > 0 ? 1 / std::sqrt(lambda) : 1.0;
    for (int i = 0; i < n; ++i) ns.P[size_t(i)][size_t(j)] = eig.eigenvectors()(i, j) * scale;
  }
  return ns;
}

LbfgsResult minimise_newton_scaled(const Objective& f, const ParamVec& z0, double h, const LbfgsOptions& options) {
  const NewtonScaling ns = newton_scaling(f, z0, h);
  bool at_start = true;  // L-BFGS first asks for w = 0, which is z0: measured already
  const Objective fw = [&](const ParamVec& w, ParamVec& gw) {
    if (std::exchange(at_start, false) && w == ParamVec{}) {
      gw = ns.gradient_to_w(ns.g0);
      return ns.f0;
    }
    ParamVec gz{};
    const double L = f(ns.to_z(w), gz);
    gw = ns.gradient_to_w(gz);
    return L;
  };
  LbfgsOptions o = options;
  o.newton_scaled = true;
  LbfgsResult r = minimise_lbfgs(fw, ParamVec{}, o);
  r.x = ns.to_z(r.x);
  r.evaluations += kNumParams;  // the Hessian's differences; its start is L-BFGS's first, counted there
  return r;
}

}  // namespace heatnet::calib
