#include "heatnet/calib/opencv_bridge.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace heatnet::calib {

std::vector<glm::dvec2> project_points_opencv(const ThermalParams& p, const std::vector<glm::dvec3>& X) {
  if (p.form != ExpForm::Full)
    throw std::invalid_argument("project_points_opencv: the small-angle pose I + xi^ is not a rotation");
  // rvec is phi itself: exp_so3(phi) is Rodrigues' formula (tests hold it to cv::Rodrigues).
  // Not cv::Rodrigues(R): OpenCV's matrix -> vector direction returns 0 below 1e-5 rad.
  const Pose T = p.pose();
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << p.xi[3], p.xi[4], p.xi[5]);
  cv::Mat tvec = (cv::Mat_<double>(3, 1) << T.t.x, T.t.y, T.t.z);
  cv::Mat K = (cv::Mat_<double>(3, 3) << p.fx, 0, p.cx, 0, p.fy, p.cy, 0, 0, 1);
  cv::Mat dist = (cv::Mat_<double>(4, 1) << p.dist[0], p.dist[1], p.dist[2], p.dist[3]);
  std::vector<cv::Point3d> pts;
  pts.reserve(X.size());
  for (const auto& x : X) pts.emplace_back(x.x, x.y, x.z);
  std::vector<cv::Point2d> out;
  if (!pts.empty()) cv::projectPoints(pts, rvec, tvec, K, dist, out);
  std::vector<glm::dvec2> res;
  res.reserve(out.size());
  for (const auto& q : out) res.emplace_back(q.x, q.y);
  return res;
}

glm::dmat3 rodrigues_opencv(glm::dvec3 rvec) {
  cv::Mat v = (cv::Mat_<double>(3, 1) << rvec.x, rvec.y, rvec.z), R;
  cv::Rodrigues(v, R);
  glm::dmat3 out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[c][r] = R.at<double>(r, c);
  return out;
}

}  // namespace heatnet::calib
