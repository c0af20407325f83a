#pragma once
// The RGB pixels the loss sums over, held fixed for a stretch of the optimisation.
//
// The loss compares edges where an RGB pixel lands inside the thermal image and counts the
// bare RGB edge where it lands outside (calib/loss.hpp: else pushing pixels out would lower
// it). That makes coverage itself part of the objective: a shorter focal length draws more of
// the RGB view into the thermal image, and each pixel drawn in trades its bare edge for a
// (smaller) difference, so the minimum sits at a shorter focal length than the truth
// (tests/calib/view_support_test.cpp: -3.2% free, +0.17% fixed). Fixing the set of pixels for a
// while, to those landing well inside at the current estimate, leaves the loss only the
// alignment to work on. The synthetic world's own focal bias at sigma 3 (0.25% short at
// 640x512) is not this one: it stays with the support fixed.
#include "heatnet/calib/camera_model.hpp"
#include "heatnet/calib/loss.hpp"

namespace heatnet::calib {

// The pair with depth and A zeroed wherever the pixel has no depth, or its point is not in
// front of the thermal camera or lands less than `margin` thermal pixels inside the border of
// the thermal image at `params`.
LossPair within_view(const LossPair& pair, const Pinhole& K_rgb, const ThermalParams& params, double margin);

}  // namespace heatnet::calib
