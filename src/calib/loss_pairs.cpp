// Preparing RGB/thermal pairs for the calibration loss: edge maps, the normalisation of
// calib/loss.hpp, the half-resolution pyramid step and the matching intrinsics.
#include <algorithm>
#include <cmath>

#include "heatnet/calib/loss.hpp"
#include "heatnet/error.hpp"
#include "heatnet/ops/image_filters.hpp"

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

std::vector<float> blur_grey(const std::vector<float>& grey, int W, int H, double sigma) {
  if (grey.size() != size_t(W) * H) throw Error("blur_grey: image size does not match");
  if (!(sigma > 0)) return grey;
  const int r = int(std::ceil(3 * sigma));
  const std::vector<double> k = ops::gaussian_kernel(2 * r + 1, sigma);
  std::vector<float> tmp(grey.size()), out(grey.size());
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double a = 0;
      for (int t = -r; t <= r; ++t) a += k[size_t(t + r)] * grey[size_t(y) * W + size_t(std::clamp(x + t, 0, W - 1))];
      tmp[size_t(y) * W + x] = float(a);
    }
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double a = 0;
      for (int t = -r; t <= r; ++t) a += k[size_t(t + r)] * tmp[size_t(std::clamp(y + t, 0, H - 1)) * W + x];
      out[size_t(y) * W + x] = float(a);
    }
  return out;
}

void keep_edges_inside_depth(LossPair& p) {
  const int W = p.width, H = p.height;
  if (p.depth.size() != size_t(W) * H || p.rgb_edge.size() != p.depth.size())
    throw Error("keep_edges_inside_depth: depth and edges do not match the image");
  const auto has = [&](size_t i) { return p.depth[i] > 0; };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      const bool inside = x > 0 && y > 0 && x + 1 < W && y + 1 < H && has(i) && has(i - 1) && has(i + 1) &&
                          has(i - W) && has(i + W);
      if (!inside) p.rgb_edge[i] = 0.0f;
    }
}

LossPair make_loss_pair(const std::vector<float>& grey, const std::vector<float>& depth, int W, int H,
                        const std::vector<float>& thermal_raw, int Wt, int Ht, double focal_ratio) {
  if (grey.size() != size_t(W) * H || depth.size() != grey.size() || thermal_raw.size() != size_t(Wt) * Ht)
    throw Error("make_loss_pair: image sizes do not match");
  LossPair p;
  p.width = W;
  p.height = H;
  p.thermal_width = Wt;
  p.thermal_height = Ht;
  p.grey = grey;
  p.depth = depth;
  p.rgb_edge = edge_magnitude(grey, W, H);
  keep_edges_inside_depth(p);
  double sum = 0;
  size_t count = 0;
  for (float e : p.rgb_edge)
    if (e > 0) sum += e, ++count;
  const double rgb_mean = count && sum > 0 ? sum / double(count) : 1.0;
  // A of the loss (edge_diff and the matched scale's G*A use it as is).
  for (float& e : p.rgb_edge) e = float(e / rgb_mean);
  double tmean = 0;
  for (float v : thermal_raw) tmean += v;
  tmean /= double(thermal_raw.size());
  std::vector<float> centred(thermal_raw.size());
  for (size_t i = 0; i < centred.size(); ++i) centred[i] = float(thermal_raw[i] - tmean);
  const std::vector<float> te = edge_magnitude(centred, Wt, Ht);
  double tsum = 0;
  for (int y = 1; y + 1 < Ht; ++y)
    for (int x = 1; x + 1 < Wt; ++x) tsum += te[size_t(y) * Wt + x];
  const double tm = Wt > 2 && Ht > 2 ? tsum / (double(Wt - 2) * (Ht - 2)) : 0.0;
  const double scale = tm > 0 ? focal_ratio / tm : 1.0;
  p.thermal.resize(centred.size());
  for (size_t i = 0; i < centred.size(); ++i) p.thermal[i] = float(centred[i] * scale);
  return p;
}

LossPair downsample(const LossPair& p, double focal_ratio) {
  const int W = p.width / 2, H = p.height / 2, Wt = p.thermal_width / 2, Ht = p.thermal_height / 2;
  std::vector<float> grey(size_t(W) * H), depth(size_t(W) * H), th(size_t(Wt) * Ht);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t a = size_t(2 * y) * p.width + 2 * x, b = a + 1, c = a + p.width, d = c + 1;
      grey[size_t(y) * W + x] = 0.25f * (p.grey[a] + p.grey[b] + p.grey[c] + p.grey[d]);
      const bool all = p.depth[a] > 0 && p.depth[b] > 0 && p.depth[c] > 0 && p.depth[d] > 0;
      depth[size_t(y) * W + x] = all ? 0.25f * (p.depth[a] + p.depth[b] + p.depth[c] + p.depth[d]) : 0.0f;
    }
  for (int y = 0; y < Ht; ++y)
    for (int x = 0; x < Wt; ++x) {
      const size_t a = size_t(2 * y) * p.thermal_width + 2 * x, c = a + p.thermal_width;
      th[size_t(y) * Wt + x] = 0.25f * (p.thermal[a] + p.thermal[a + 1] + p.thermal[c] + p.thermal[c + 1]);
    }
  return make_loss_pair(grey, depth, W, H, th, Wt, Ht, focal_ratio);
}

EdgeScale parse_edge_scale(const std::string& name) {
  if (name == "fixed") return EdgeScale::Fixed;
  if (name == "matched") return EdgeScale::Matched;
  if (name == "centred") return EdgeScale::Centred;
  throw UsageError("unknown edge scale '" + name + "' (fixed, matched or centred)");
}

MatchedScale matched_scale(double uu, double uw, double ww) {
  // |u - k w|^2 with k = |u| / |w|: 2 uu - 2 k uw; its gradient in w is -2 k (u - c w) with
  // c = uw / ww, written over u and u - w. No thermal sample at all: the loss is uu, flat.
  if (!(ww > 1e-30)) return {uu, 0.0, 0.0};
  const double k = std::sqrt(uu / ww), c = uw / ww;
  return {2 * uu - 2 * k * uw, k * (1 - c), k * c};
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
