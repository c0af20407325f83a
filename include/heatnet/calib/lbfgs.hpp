#pragma once
// A small L-BFGS minimiser for the calibrator's 14 parameters on a deterministic objective
// (the loss over all pairs): Adam on random batches stalls in the objective's long valleys
// (a small rotation against a principal-point shift, k1 against the focal length), where the
// gradient is weak beside the batch noise; a quasi-Newton step on the whole objective follows
// them.
#include <functional>

#include "heatnet/calib/camera_model.hpp"

namespace heatnet::calib {

// f(x, grad) returns the objective at x and writes its gradient.
using Objective = std::function<double(const ParamVec&, ParamVec&)>;

struct LbfgsOptions {
  int iterations = 40;      // quasi-Newton steps
  int memory = 8;           // (s, y) pairs kept
  int max_backtracks = 12;  // halvings of a step before giving up
  double armijo = 1e-4;     // sufficient-decrease constant
  // The variables are Newton-scaled (calib/curvature.hpp): a first step (or a restart) tries
  // the whole -gradient, the Newton step, instead of unit length in the largest coordinate.
  bool newton_scaled = false;
  // Called after each accepted step with (step, objective).
  std::function<void(int, double)> progress;
};

struct LbfgsResult {
  ParamVec x{};
  double value = 0;
  int steps = 0;         // accepted steps
  int evaluations = 0;   // objective evaluations
};

// Minimises f from x0. The variables should be scaled so that a unit change in each is about
// equally significant (the calibrator divides by its per-parameter step sizes): the first
// step is a gradient step of unit length in the largest coordinate. Stops after `iterations`
// steps or when no step along the search direction lowers f.
LbfgsResult minimise_lbfgs(const Objective& f, const ParamVec& x0, const LbfgsOptions& options = {});

}  // namespace heatnet::calib
