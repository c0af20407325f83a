#pragma once
// The target-less calibrator: Adam on the 14 thermal parameters over random batches of
// RGB/thermal pairs, with the GPU loss of calib/loss.hpp, optionally coarse to fine.
//
// Paper defaults (REFERENCE.md): 600 random pairs, batch 10, 8000 iterations, step halved
// every 500. Adam runs on the host in double: 14 numbers, and a float focal length near 500
// could not resolve the last steps of the schedule (float spacing there is 3e-5).
// Step sizes are per parameter (Adam's step is about its learning rate, whatever the
// gradient's scale): translation 2e-4 m, rotation 5e-4 rad, focal length and principal point
// 0.5 px per 640 thermal columns, k1 2e-3, k2 1e-3, p1 p2 1e-4, times `lr_scale`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "heatnet/calib/loss.hpp"

namespace heatnet::gpu {
class Device;
}

namespace heatnet::calib {

struct Stage {
  int level = 0;            // pyramid level: images halved `level` times
  int iterations = 8000;
  int halve_every = 500;    // step size halved every this many iterations of the stage
  double lr_scale = 1;      // of the step sizes above at the stage's start
  double blur_sigma = 0;    // > 0: this stage's Gaussian (in its level's pixels), else the loss config's
  int blur_taps = 0;        // with blur_sigma
  // L-BFGS on the loss over all pairs instead of Adam on batches: `iterations` quasi-Newton
  // steps (halve_every and lr_scale unused). Deterministic, and it follows the objective's
  // valleys, which batch noise hides from Adam; each step costs all pairs (about 1.3
  // evaluations of them on average).
  bool lbfgs = false;
  // With lbfgs: first measure the 14x14 Hessian by differences of the gradient at the stage's
  // start and run L-BFGS in Newton-scaled variables (calib/curvature.hpp; 14 more
  // evaluations), so that its first steps follow the objective's valleys.
  bool newton = false;
  // With lbfgs: > 0 runs the stage on the first `max_pairs` pairs only (the pairs are a seeded
  // random draw already): each of its steps costs all the pairs it uses, and at 640x512 the
  // paper's 600 would make a full-resolution Newton stage cost hours.
  int max_pairs = 0;
};

struct CalibOptions {
  // The paper's schedule: one full-resolution stage (calibrate's own default is named_schedule("auto", ...)).
  std::vector<Stage> stages{Stage{}};
  int batch = 10;
  uint64_t seed = 1;
  LossConfig loss;                     // K_rgb of the finest level; blur 51 taps, sigma 3
  // At every stage's start, leave out the RGB pixels the thermal camera cannot see at the
  // current estimate (calib/occlusion.hpp).
  bool mask_occlusion = false;
  // Sum the loss over a fixed set of pixels, those landing inside the thermal image at the
  // estimate of the stage's start, renewed at every halving of its step
  // (calib/view_support.hpp): removes coverage's pull towards shorter focal lengths (not the
  // bias that dominates on the synthetic world; off by default).
  bool fixed_support = false;
  // Optimise in the optical-axis coordinates (calib/axis_coordinates.hpp): cx, cy replaced by
  // where the RGB optical axis lands, so that the rotation-principal point valley is one
  // coordinate.
  bool axis_coordinates = false;
  // Called after every iteration: (iteration done, total, loss of the batch).
  std::function<void(int, int, double)> progress;
};

// Named schedules. "auto" (the default): coarse to fine, as deep as the thermal image is
// wide, so that its coarsest level is about 40 thermal pixels across (level 2 of a 160-pixel
// camera, level 4 of a 640-pixel one): Adam on three levels from there (600 iterations halved
// every 200, 500 halved every 170 from half the step, 150 halved every 50 from a quarter),
// 500 more on the third at sigma 1 (7 taps) from half the step, a newton stage at sigma 0.5
// (5 taps; 40 steps on level 0, else 20), then one short newton stage on each finer level
// (10 steps at sigma 0.75, 5 taps; then 6 at sigma 1, 11 taps), every newton stage on at most
// 160 pairs. On a 160-pixel camera that is "pyramid-newton". Why not the paper's schedule:
// the paper's sigma-3 loss has its own minimum 0.4-0.5 px from the truth at 640x512 on the
// synthetic world (ARCHITECTURE.md, calibration), so no optimiser ends closer on it.
// "paper": 8000 iterations at full resolution, halved every 500, at the loss config's blur
// (the paper's sigma 3). "pyramid" (1/4 resolution 600 iterations halved every 200, 1/2
// resolution 500 halved every 170 from half the step, full resolution 150 halved every 50
// from a quarter), "pyramid2" (1/2 resolution 600 halved every 200, full resolution 300
// halved every 100 from half the step: the 1/4 level of a small rig is smaller than the
// blur's aperture), "pyramid-fine" (pyramid, then 1000 full-resolution iterations with a
// sigma-1, 7-tap blur from half the step: the wide blur's minimum is pulled by unrelated
// edges nearby, see calib/loss.hpp), "pyramid-lbfgs" (pyramid, 500 iterations at sigma 1,
// then 40 L-BFGS steps on all pairs at sigma 0.5, 5 taps: the batch noise hides the
// objective's valleys from Adam), "pyramid-newton" (the same with the last stage a newton
// one). A name with ':' is a stage list: "L:ITERS:HALVE:LR[:SIGMA:TAPS]" (Adam),
// "lbfgs:L:STEPS[:SIGMA:TAPS]" or "newton:L:STEPS[:SIGMA:TAPS]" (L-BFGS in Newton-scaled
// variables), comma-separated; a bad one is a UsageError naming the stage. `thermal_width`
// (pixels, > 0) sizes "auto"; `iterations` > 0 rescales the iteration counts (and halving
// periods) to that total.
std::vector<Stage> named_schedule(const std::string& name, int thermal_width, int iterations = 0);

struct CalibRun {
  ThermalParams params;
  // Mean loss of the last 10 iterations: of their batches, or over all pairs after L-BFGS.
  double final_loss = 0;
  // Iterations of the schedule: an L-BFGS stage that stops early (no step lowers the loss)
  // counts all its steps, its last loss repeated in the curve.
  long long iterations = 0;
  std::vector<double> loss_curve;  // per iteration
  double seconds = 0;
};

// `pairs` are the finest level; `init` the starting parameters at that level.
CalibRun calibrate(gpu::Device& device, const std::vector<LossPair>& pairs, const ThermalParams& init,
                   const CalibOptions& options);

}  // namespace heatnet::calib
