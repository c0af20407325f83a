// Preparing RGB/thermal pairs for the calibration loss: edge maps, the normalisation of
// calib/loss.hpp, the half-resolution pyramid step and the matching intrinsics.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "heatnet/calib/loss.hpp"
#include "heatnet/error.hpp"

namespace heatnet::calib {

std::vector<float> edge_magnitude(const std::vector<float>& img, int W, int H) {
  std::vector<float> out(size_t(W) * H, 0.0f);
  for (int y = 1; y + 1 < H; ++y)
    for (int x = 1; x + 1 < W; ++x) {
      const size_t i = size_t(y) * W + x;
      const double gx = 0.5 * (double(img[i + 1]) - img[i - 1]), gy = 0.5 * (double(img[i + W]) - img[i - W]);
      out[i] = float(std::sqrt(gx * gx + gy * gy + 1e-6));
    }
  return out;
}

namespace {
// Gaussian smoothing (replicated border) of a W x H image; sigma <= 0 returns it unchanged.
std::vector<float> smoothed(const std::vector<float>& img, int W, int H, double sigma) {
  if (!(sigma > 0)) return img;
  std::vector<float> out(img.size());
  cv::Mat src(H, W, CV_32F, const_cast<float*>(img.data())), dst(H, W, CV_32F, out.data());
  cv::GaussianBlur(src, dst, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  return out;
}
}  // namespace

LossPair make_loss_pair(const std::vector<float>& grey_in, const std::vector<float>& depth, int W, int H,
                        const std::vector<float>& thermal_in, int Wt, int Ht, double smooth) {
  if (grey_in.size() != size_t(W) * H || depth.size() != grey_in.size() || thermal_in.size() != size_t(Wt) * Ht)
    throw Error("make_loss_pair: image sizes do not match");
  LossPair p;
  p.width = W;
  p.height = H;
  p.thermal_width = Wt;
  p.thermal_height = Ht;
  p.smooth = smooth;
  p.grey = smoothed(grey_in, W, H, smooth);  // the next pyramid level smooths both images again
  p.depth = depth;
  p.rgb_edge = edge_magnitude(p.grey, W, H);
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < p.rgb_edge.size(); ++i)
    if (depth[i] > 0 && p.rgb_edge[i] > 0) sum += p.rgb_edge[i], ++count;
  const double rgb_mean = count && sum > 0 ? sum / double(count) : 1.0;
  for (float& e : p.rgb_edge) e = float(e / rgb_mean);
  p.thermal_grey = smoothed(thermal_in, Wt, Ht, smooth);
  double tmean = 0;
  for (float v : p.thermal_grey) tmean += v;
  tmean /= double(p.thermal_grey.size());
  for (float& v : p.thermal_grey) v = float(v - tmean);
  p.thermal = edge_magnitude(p.thermal_grey, Wt, Ht);
  double tsum = 0;
  for (int y = 1; y + 1 < Ht; ++y)
    for (int x = 1; x + 1 < Wt; ++x) tsum += p.thermal[size_t(y) * Wt + x];
  const double tm = Wt > 2 && Ht > 2 ? tsum / (double(Wt - 2) * (Ht - 2)) : 0.0;
  if (tm > 0)
    for (float& v : p.thermal) v = float(v / tm);
  return p;
}

LossPair downsample(const LossPair& p) {
  const int W = p.width / 2, H = p.height / 2, Wt = p.thermal_width / 2, Ht = p.thermal_height / 2;
  std::vector<float> grey(size_t(W) * H), depth(size_t(W) * H), th(size_t(Wt) * Ht);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t a = size_t(2 * y) * p.width + 2 * x, b = a + 1, c = a + p.width, d = c + 1;
      grey[size_t(y) * W + x] = 0.25f * (p.grey[a] + p.grey[b] + p.grey[c] + p.grey[d]);
      const bool all = p.depth[a] > 0 && p.depth[b] > 0 && p.depth[c] > 0 && p.depth[d] > 0;
      depth[size_t(y) * W + x] = all ? 0.25f * (p.depth[a] + p.depth[b] + p.depth[c] + p.depth[d]) : 0.0f;
    }
  const std::vector<float>& t = p.thermal_grey;
  for (int y = 0; y < Ht; ++y)
    for (int x = 0; x < Wt; ++x) {
      const size_t a = size_t(2 * y) * p.thermal_width + 2 * x, c = a + p.thermal_width;
      th[size_t(y) * Wt + x] = 0.25f * (t[a] + t[a + 1] + t[c] + t[c + 1]);
    }
  return make_loss_pair(grey, depth, W, H, th, Wt, Ht, p.smooth);
}

LossPair restrict_to_view(const LossPair& p, const ThermalParams& params, const Pinhole& K, double margin) {
  LossPair out = p;
  const double mx = margin * p.thermal_width, my = margin * p.thermal_height;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      float& d = out.depth[size_t(y) * p.width + x];
      if (!(d > 0)) continue;
      glm::dvec2 q;
      if (!project(params, back_project(K, x, y, d), q) || !(q.x >= mx && q.x <= p.thermal_width - 1 - mx && q.y >= my &&
                                                             q.y <= p.thermal_height - 1 - my))
        d = 0;
    }
  return out;
}

ThermalParams scale_params(const ThermalParams& p, double s) {
  ThermalParams q = p;
  q.fx = p.fx * s;
  q.fy = p.fy * s;
  q.cx = (p.cx + 0.5) * s - 0.5;
  q.cy = (p.cy + 0.5) * s - 0.5;
  return q;
}

Pinhole scale_pinhole(const Pinhole& K, double s) {
  return {K.fx * s, K.fy * s, (K.cx + 0.5) * s - 0.5, (K.cy + 0.5) * s - 0.5};
}

}  // namespace heatnet::calib
