#pragma once
// OpenCV's own implementations of the camera model, behind std/GLM types: the oracle the tests
// hold calib's model to, and the entry the target-based baseline (cv::stereoCalibrate) will use.
#include <glm/glm.hpp>
#include <vector>

#include "heatnet/calib/camera_model.hpp"

namespace heatnet::calib {

// cv::projectPoints with rvec = phi (the rotation part of xi, a rotation vector), tvec = t of
// exp(xi), K from p and distCoeffs = (k1, k2, p1, p2), in double precision. Full form only
// (throws std::invalid_argument for ExpForm::SmallAngle, whose I + phi^ is not a rotation).
std::vector<glm::dvec2> project_points_opencv(const ThermalParams& p, const std::vector<glm::dvec3>& X_rgb);
// cv::Rodrigues of a rotation vector.
glm::dmat3 rodrigues_opencv(glm::dvec3 rvec);

}  // namespace heatnet::calib
