// Calibration accuracy against the truth (calib/accuracy.hpp).
#include "heatnet/calib/accuracy.hpp"

#include <algorithm>
#include <cmath>

namespace heatnet::calib {

AccuracyMetrics calibration_accuracy(const ThermalParams& est, const ThermalParams& truth, const Pinhole& K,
                                     const std::vector<FrameData>& frames) {
  AccuracyMetrics m;
  double sum = 0;
  long long n = 0;
  for (const auto& f : frames)
    for (int y = 0; y < f.height; y += 2)
      for (int x = 0; x < f.width; x += 2) {
        const float d = f.depth[size_t(y) * f.width + x];
        if (!(d > 0)) continue;
        glm::dvec2 qt, qe;
        const glm::dvec3 X = back_project(K, x, y, d);
        if (!project(truth, X, qt) || !(qt.x >= 0 && qt.x <= f.thermal_width - 1 && qt.y >= 0 && qt.y <= f.thermal_height - 1))
          continue;
        if (!project(est, X, qe)) continue;
        sum += glm::length(qe - qt);
        ++n;
      }
  m.reproj_px = n ? sum / double(n) : NAN;
  const Pose Te = est.pose(), Tt = truth.pose();
  const glm::dmat3 dR = Te.R * glm::transpose(Tt.R);
  m.rot_deg = glm::length(log_so3(dR)) * 180 / 3.14159265358979323846;
  m.trans_cm = glm::length(Te.t - Tt.t) * 100;
  m.focal_pct = 100 * std::max(std::abs(est.fx / truth.fx - 1), std::abs(est.fy / truth.fy - 1));
  m.pp_px = std::hypot(est.cx - truth.cx, est.cy - truth.cy);
  m.rot_axes_deg = log_so3(dR) * (180 / 3.14159265358979323846);
  m.trans_axes_cm = (Te.t - Tt.t) * 100.0;
  m.focal_axes_pct = {100 * (est.fx / truth.fx - 1), 100 * (est.fy / truth.fy - 1)};
  m.pp_axes_px = {est.cx - truth.cx, est.cy - truth.cy};
  return m;
}

ThermalParams true_params(const synth::Rig& rig) {
  ThermalParams t;
  t.xi = log_se3(rig.thermal_from_left);
  t.fx = rig.thermal.fx;
  t.fy = rig.thermal.fy;
  t.cx = rig.thermal.cx;
  t.cy = rig.thermal.cy;
  t.dist = rig.thermal.dist;
  return t;
}

}  // namespace heatnet::calib
