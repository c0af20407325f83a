// The optical-axis coordinates of calib/axis_coordinates.hpp. Indices: 3-5 phi (x y z),
// 6-9 fx fy cx cy. With R = exp(phi), R e_z = (phi_y, -phi_x, 1) to first order, so the far
// optical-axis point lands at (cx + fx phi_y, cy - fy phi_x); distortion does not move it
// there (its derivative at the principal point is the identity).
#include "heatnet/calib/axis_coordinates.hpp"

namespace heatnet::calib {

namespace {
constexpr size_t kPhiX = 3, kPhiY = 4, kCx = 8, kCy = 9;
}

// The map is a shear that leaves phi alone, so its inverse is the same shear negated.
ParamVec AxisCoordinates::sheared(const ParamVec& a, double sign) const {
  ParamVec b = a;
  if (!enabled) return b;
  b[kCx] += sign * fx0 * a[kPhiY];
  b[kCy] -= sign * fy0 * a[kPhiX];
  return b;
}

ParamVec AxisCoordinates::to_search(const ParamVec& theta) const { return sheared(theta, 1); }
ParamVec AxisCoordinates::to_params(const ParamVec& v) const { return sheared(v, -1); }

ParamVec AxisCoordinates::gradient_to_search(const ParamVec& g) const {
  ParamVec gv = g;
  if (!enabled) return gv;
  // theta_cx = v_cx - fx0 v_phiy, theta_cy = v_cy + fy0 v_phix.
  gv[kPhiY] = g[kPhiY] - fx0 * g[kCx];
  gv[kPhiX] = g[kPhiX] + fy0 * g[kCy];
  return gv;
}

}  // namespace heatnet::calib
