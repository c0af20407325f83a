// Depth from the rectified RGB stereo pair with OpenCV's semi-global matcher. The disparity
// range covers depths from 1.5 m (rounded up to OpenCV's multiple of 16, at most 256); a
// left-right check and the speckle filter drop unreliable matches, which become "no depth";
// so do far matches and a 2-pixel rim of every valid region (below).
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "heatnet/calib/drive.hpp"
#include "heatnet/error.hpp"

namespace heatnet::calib {

std::vector<float> stereo_depth(const std::vector<uint8_t>& left, const std::vector<uint8_t>& right, int W, int H,
                                double f, double baseline) {
  if (left.size() != size_t(W) * H || right.size() != left.size()) throw Error("stereo_depth: image sizes differ");
  const int max_disp = std::clamp(int(std::ceil(f * baseline / 1.5 / 16.0)) * 16, 16, 256);
  const int block = 5;
  auto sgbm = cv::StereoSGBM::create(0, max_disp, block, 8 * block * block, 32 * block * block, 1, 0, 10, 100, 1,
                                     cv::StereoSGBM::MODE_SGBM);
  cv::Mat l(H, W, CV_8UC1, const_cast<uint8_t*>(left.data())), r(H, W, CV_8UC1, const_cast<uint8_t*>(right.data()));
  cv::Mat disp;
  sgbm->compute(l, r, disp);  // CV_16S, disparity * 16; invalid < 0
  // Only matches at least 2 px of disparity (nearer than f b / 2) and 2 px inside a valid
  // region survive: the matcher fattens foreground into the sky and textureless background at
  // depth edges, exactly where the loss's edges are (on the synthetic rig 8% of its depth
  // pixels had no true depth at all).
  cv::Mat valid(H, W, CV_8U);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) valid.at<uint8_t>(y, x) = disp.at<int16_t>(y, x) >= 2 * 16 ? 255 : 0;
  cv::erode(valid, valid, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  std::vector<float> depth(size_t(W) * H, 0.0f);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (valid.at<uint8_t>(y, x)) depth[size_t(y) * W + x] = float(f * baseline / (disp.at<int16_t>(y, x) / 16.0));
  return depth;
}

void fill_depth_rows(std::vector<float>& depth, int W, int H) {
  if (depth.size() != size_t(W) * H) throw Error("fill_depth_rows: size mismatch");
  for (int y = 0; y < H; ++y) {
    float* row = depth.data() + size_t(y) * W;
    int prev = -1;  // last column with depth
    for (int x = 0; x <= W; ++x) {
      if (x < W && !(row[x] > 0)) continue;
      if (x - prev > 1) {  // a gap (prev, x)
        float v = 0;
        if (prev >= 0 && x < W) v = std::max(row[prev], row[x]);
        else if (prev >= 0) v = row[prev];
        else if (x < W) v = row[x];
        for (int k = prev + 1; k < x; ++k) row[k] = v;
      }
      prev = x;
    }
  }
}

}  // namespace heatnet::calib
