#pragma once
// The optimiser's coordinates for the 14 thermal parameters.
//
// A small rotation about the thermal camera's x or y axis moves the whole thermal image by
// about f * angle, and so does the principal point: the loss barely tells them apart (the
// issue's "rotation against a principal-point shift"). In the plain parameters that valley runs
// diagonally between phi_y and cx (and phi_x and cy), where per-parameter steps (Adam) cross it
// instead of following it. The axis coordinates replace cx, cy by where a far point on the
// optical axis lands, a_x = cx + fx0 * phi_y and a_y = cy - fy0 * phi_x (fx0, fy0: the focal
// lengths at the start, so the map is linear and its gradient exact). A rotation with a_x, a_y
// held then moves along the valley, and one coordinate walks it.
#include "heatnet/calib/camera_model.hpp"

namespace heatnet::calib {

struct AxisCoordinates {
  bool enabled = false;
  double fx0 = 0, fy0 = 0;

  // theta (the model's parameters) -> the optimiser's variables, and back.
  ParamVec to_search(const ParamVec& theta) const;
  ParamVec to_params(const ParamVec& v) const;
  // d/dv from d/dtheta (the transpose of d theta / d v).
  ParamVec gradient_to_search(const ParamVec& g_theta) const;

 private:
  ParamVec sheared(const ParamVec& a, double sign) const;
};

}  // namespace heatnet::calib
