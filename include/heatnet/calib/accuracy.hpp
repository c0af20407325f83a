#pragma once
// How close a thermal calibration is to the truth (issue 7's five numbers), shared by
// `heatnet calib-experiment` (target-less) and `heatnet calib-compare` (any CALIB.json, e.g.
// the target-based baseline's): the mean distance in thermal pixels between where left RGB
// pixels with true depth land under the estimated and the true calibration (every second
// pixel in x and y, those the truth puts inside the thermal image), the rotation error
// (degrees, angle of R_est R_true^T), translation error (cm), focal error (%, the worse of fx
// and fy) and principal point error (px).
#include <vector>

#include "heatnet/calib/camera_model.hpp"
#include "heatnet/calib/drive.hpp"
#include "heatnet/synth/rig.hpp"

namespace heatnet::calib {

struct AccuracyMetrics {
  double reproj_px = 0, rot_deg = 0, trans_cm = 0, focal_pct = 0, pp_px = 0;
  // The same per axis, to see which way an estimate went: rotation vector of R_est R_true^T
  // (deg, thermal frame), t_est - t_true (cm), fx and fy (%), cx and cy (px).
  glm::dvec3 rot_axes_deg{0.0}, trans_axes_cm{0.0};
  glm::dvec2 focal_axes_pct{0.0}, pp_axes_px{0.0};
};

AccuracyMetrics calibration_accuracy(const ThermalParams& est, const ThermalParams& truth, const Pinhole& K_rgb,
                                     const std::vector<FrameData>& frames);

// The thermal parameters of a synthetic rig (its true calibration).
ThermalParams true_params(const synth::Rig& rig);

}  // namespace heatnet::calib
