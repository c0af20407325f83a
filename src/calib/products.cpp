// Aligned thermal, camchain YAML and pictures (calib/products.hpp).
#include "heatnet/calib/products.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "heatnet/io/atomic_file.hpp"
#include "heatnet/io/image.hpp"

namespace heatnet::calib {

std::vector<uint16_t> align_thermal(const std::vector<uint16_t>& raw, int Wt, int Ht, const std::vector<float>& depth,
                                    int W, int H, const ThermalParams& params, const Pinhole& K) {
  std::vector<uint16_t> out(size_t(W) * H, 0);
  ThermalParams far = params;  // depth 0: only the rotation acts (a point at infinity)
  far.xi = log_se3(Pose{exp_se3(params.xi, params.form).R, glm::dvec3(0.0)});
  far.form = ExpForm::Full;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float d = depth[size_t(y) * W + x];
      glm::dvec2 q;
      const bool ok = d > 0 ? project(params, back_project(K, x, y, d), q) : project(far, back_project(K, x, y, 1.0), q);
      if (!ok || !(q.x >= 0 && q.x <= Wt - 1 && q.y >= 0 && q.y <= Ht - 1)) continue;
      const int x0 = std::min(int(q.x), Wt - 1), y0 = std::min(int(q.y), Ht - 1);
      const int x1 = std::min(x0 + 1, Wt - 1), y1 = std::min(y0 + 1, Ht - 1);
      const double ax = q.x - x0, ay = q.y - y0;
      auto T = [&](int xx, int yy) { return double(raw[size_t(yy) * Wt + xx]); };
      const double v = (1 - ay) * ((1 - ax) * T(x0, y0) + ax * T(x1, y0)) + ay * ((1 - ax) * T(x0, y1) + ax * T(x1, y1));
      out[size_t(y) * W + x] = uint16_t(std::clamp(std::lround(v), 1L, 65535L));
    }
  return out;
}

void write_camchain(const std::filesystem::path& path, const ThermalParams& p, const Pinhole& K, int W, int H, int Wt,
                    int Ht) {
  const Mat4 T = to_matrix(exp_se3(p.xi, ExpForm::Full));
  std::ostringstream s;
  s.precision(12);
  s << "# heatnet calibrate: cam0 = fl_rgb (rectified left RGB), cam1 = fl_ir (thermal)\n";
  s << "cam0:\n  camera_model: pinhole\n  intrinsics: [" << K.fx << ", " << K.fy << ", " << K.cx << ", " << K.cy
    << "]\n  distortion_model: radtan\n  distortion_coeffs: [0, 0, 0, 0]\n  resolution: [" << W << ", " << H
    << "]\n  rostopic: /fl_rgb\n";
  s << "cam1:\n  T_cn_cnm1:\n";
  for (int r = 0; r < 4; ++r) s << "  - [" << T[r][0] << ", " << T[r][1] << ", " << T[r][2] << ", " << T[r][3] << "]\n";
  s << "  camera_model: pinhole\n  intrinsics: [" << p.fx << ", " << p.fy << ", " << p.cx << ", " << p.cy
    << "]\n  distortion_model: radtan\n  distortion_coeffs: [" << p.dist[0] << ", " << p.dist[1] << ", " << p.dist[2]
    << ", " << p.dist[3] << "]\n  resolution: [" << Wt << ", " << Ht << "]\n  rostopic: /fl_ir\n";
  io::write_atomic(path, s.str());
}

void write_edge_overlay(const std::filesystem::path& path, const LossPair& pair, const ThermalParams& params,
                        const Pinhole& K) {
  const int W = pair.width, H = pair.height, Wt = pair.thermal_width, Ht = pair.thermal_height;
  std::vector<float> S(size_t(W) * H, 0.0f);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float d = pair.depth[size_t(y) * W + x];
      glm::dvec2 q;
      if (!(d > 0) || !project(params, back_project(K, x, y, d), q)) continue;
      if (!(q.x >= 0 && q.x <= Wt - 1 && q.y >= 0 && q.y <= Ht - 1)) continue;
      S[size_t(y) * W + x] = pair.thermal[size_t(std::lround(q.y)) * Wt + size_t(std::lround(q.x))];
    }
  const std::vector<float> e = edge_magnitude(S, W, H);
  io::Image im = io::Image::make(W, H, 3, 8);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      const uint8_t g = uint8_t(std::clamp(pair.grey[i] * 200.0f, 0.0f, 200.0f));
      const float edge = std::clamp(e[i] / 2.0f, 0.0f, 1.0f);
      im.at8(x, y, 0) = uint8_t(std::clamp(g + edge * 255.0f, 0.0f, 255.0f));
      im.at8(x, y, 1) = uint8_t(g * (1 - edge));
      im.at8(x, y, 2) = uint8_t(g * (1 - edge));
    }
  io::write_image(path, im);
}

void write_loss_plot(const std::filesystem::path& path, const std::vector<double>& loss) {
  const int W = 640, H = 360, m = 20;
  io::Image im = io::Image::make(W, H, 3, 8);
  std::fill(im.u8.begin(), im.u8.end(), uint8_t(255));
  double lo = 1e300, hi = -1e300;
  for (double v : loss)
    if (v > 0) lo = std::min(lo, std::log10(v)), hi = std::max(hi, std::log10(v));
  for (int x = m; x < W - m; ++x) im.at8(x, H - m, 0) = im.at8(x, H - m, 1) = im.at8(x, H - m, 2) = 0;
  for (int y = m; y < H - m; ++y) im.at8(m, y, 0) = im.at8(m, y, 1) = im.at8(m, y, 2) = 0;
  if (loss.empty() || !(hi >= lo)) return io::write_image(path, im);
  if (hi - lo < 1e-9) hi = lo + 1;
  for (size_t i = 0; i < loss.size(); ++i) {
    if (!(loss[i] > 0)) continue;
    const int x = m + int(double(i) / std::max<size_t>(1, loss.size() - 1) * (W - 2 * m - 1));
    const int y = H - m - 1 - int((std::log10(loss[i]) - lo) / (hi - lo) * (H - 2 * m - 2));
    im.at8(x, y, 0) = 200;
    im.at8(x, y, 1) = 30;
    im.at8(x, y, 2) = 30;
  }
  io::write_image(path, im);
}

}  // namespace heatnet::calib
