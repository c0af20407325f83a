// The optical-axis coordinates of calib/axis_coordinates.hpp. Indices: 3-5 phi (x y z),
// 6-9 fx fy cx cy. With R = exp(phi), R e_z = (phi_y, -phi_x, 1) to first order, so the far
// optical-axis point lands at (cx + fx phi_y, cy - fy phi_x); distortion does not move it
// there (its derivative at the principal point is the identity).
#include "heatnet/calib/axis_coordinates.hpp"

namespace heatnet::calib {

namespace {
constexpr size_t kPhiX = 3, kPhiY = 4, kCx = 8, kCy = 9;
}

ParamVec AxisCoordinates::to_search(const ParamVec& theta) const {
  ParamVec v = theta;
  if (!enabled) return v;
  v[kCx] = theta[kCx] + fx0 * theta[kPhiY];
  v[kCy] = theta[kCy] - fy0 * theta[kPhiX];
  return v;
}

ParamVec AxisCoordinates::to_params(const ParamVec& v) const {
  ParamVec theta = v;
  if (!enabled) return theta;
  theta[kCx] = v[kCx] - fx0 * v[kPhiY];
  theta[kCy] = v[kCy] + fy0 * v[kPhiX];
  return theta;
}

ParamVec AxisCoordinates::gradient_to_search(const ParamVec& g) const {
  ParamVec gv = g;
  if (!enabled) return gv;
  // theta_cx = v_cx - fx0 v_phiy, theta_cy = v_cy + fy0 v_phix.
  gv[kPhiY] = g[kPhiY] - fx0 * g[kCx];
  gv[kPhiX] = g[kPhiX] + fy0 * g[kCy];
  return gv;
}

}  // namespace heatnet::calib
