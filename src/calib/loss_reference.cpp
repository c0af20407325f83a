// The calibration loss in double precision on the CPU: the oracle the GPU loss and the
// finite-difference checks are held to (formulas in calib/loss.hpp).
#include <cmath>

#include "heatnet/calib/loss.hpp"
#include "heatnet/error.hpp"
#include "heatnet/ops/image_filters.hpp"

namespace heatnet::calib {
namespace {

// Separable correlation along x then y with a zero border; symmetric taps make it self-adjoint.
std::vector<double> blur(const std::vector<double>& in, int W, int H, const std::vector<double>& k) {
  const int r = int(k.size()) / 2;
  std::vector<double> tmp(in.size(), 0.0), out(in.size(), 0.0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double acc = 0;
      for (int t = 0; t < int(k.size()); ++t) {
        int xx = x + t - r;
        if (xx >= 0 && xx < W) acc += k[size_t(t)] * in[size_t(y) * W + xx];
      }
      tmp[size_t(y) * W + x] = acc;
    }
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double acc = 0;
      for (int t = 0; t < int(k.size()); ++t) {
        int yy = y + t - r;
        if (yy >= 0 && yy < H) acc += k[size_t(t)] * tmp[size_t(yy) * W + x];
      }
      out[size_t(y) * W + x] = acc;
    }
  return out;
}

}  // namespace

double loss_reference(const std::vector<const LossPair*>& pairs, const ThermalParams& params, const LossConfig& cfg,
                      ParamVec* grad) {
  if (pairs.empty()) throw Error("loss_reference: no pairs");
  const std::vector<double> k = ops::gaussian_kernel(cfg.blur_taps, cfg.blur_sigma);
  const int W = pairs[0]->width, H = pairs[0]->height;
  const double N = double(pairs.size()) * W * H;
  const size_t n = size_t(W) * H;
  double L = 0;
  if (grad) grad->fill(0.0);
  for (const LossPair* pp : pairs) {
    const LossPair& p = *pp;
    if (p.width != W || p.height != H) throw Error("loss_reference: pairs of different sizes");
    const int Wt = p.thermal_width, Ht = p.thermal_height;
    std::vector<double> S(n, 0.0), Su(n, 0.0), Sv(n, 0.0);
    std::vector<uint8_t> M0(n, 0);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = size_t(y) * W + x;
        const double d = p.depth[i];
        if (!(d > 0)) continue;
        M0[i] = 1;  // depth, not (yet) sampled
        glm::dvec2 q;
        if (!project(params, back_project(cfg.K_rgb, x, y, d), q)) continue;
        if (!(q.x >= 0 && q.x <= Wt - 1 && q.y >= 0 && q.y <= Ht - 1)) continue;
        const int x0 = std::min(int(std::floor(q.x)), Wt - 1), y0 = std::min(int(std::floor(q.y)), Ht - 1);
        const int x1 = std::min(x0 + 1, Wt - 1), y1 = std::min(y0 + 1, Ht - 1);
        const double ax = q.x - x0, ay = q.y - y0;
        auto T = [&](int xx, int yy) { return double(p.thermal[size_t(yy) * Wt + xx]); };
        const double t00 = T(x0, y0), t10 = T(x1, y0), t01 = T(x0, y1), t11 = T(x1, y1);
        S[i] = (1 - ay) * ((1 - ax) * t00 + ax * t10) + ay * ((1 - ax) * t01 + ax * t11);
        Su[i] = (1 - ay) * (t10 - t00) + ay * (t11 - t01);
        Sv[i] = (1 - ax) * (t01 - t00) + ax * (t11 - t10);
        M0[i] = 2;
      }
    // E = A - S: A the RGB edges where there is depth, S the sampled thermal edges.
    std::vector<double> A(n, 0.0), Sm(n, 0.0), cx(n, 0.0), cy(n, 0.0);
    for (int y = 1; y + 1 < H; ++y)
      for (int x = 1; x + 1 < W; ++x) {
        const size_t i = size_t(y) * W + x;
        if (M0[i]) A[i] = p.rgb_edge[i];
        if (!(M0[i] == 2 && M0[i - 1] == 2 && M0[i + 1] == 2 && M0[i - W] == 2 && M0[i + W] == 2)) continue;
        const double gx = 0.5 * (S[i + 1] - S[i - 1]), gy = 0.5 * (S[i + W] - S[i - W]);
        const double mag = std::sqrt(gx * gx + gy * gy + 1e-6);
        Sm[i] = mag;
        cx[i] = -gx / mag;
        cy[i] = -gy / mag;
      }
    const std::vector<double> u = blur(A, W, H, k), w = blur(Sm, W, H, k);
    // B: what dL/dE is, blurred, up to the factor 2 / N.
    std::vector<double> B(n, 0.0);
    if (cfg.edge_scale == EdgeScale::Fixed) {
      for (size_t i = 0; i < n; ++i) {
        B[i] = u[i] - w[i];
        L += B[i] * B[i] / N;
      }
    } else {  // Matched; Centred the same on the maps less their means
      double mu = 0, mw = 0;
      if (cfg.edge_scale == EdgeScale::Centred) {
        for (size_t i = 0; i < n; ++i) mu += u[i], mw += w[i];
        mu /= double(n);
        mw /= double(n);
      }
      double uu = 0, uw = 0, ww = 0;
      for (size_t i = 0; i < n; ++i) uu += (u[i] - mu) * (u[i] - mu), uw += (u[i] - mu) * (w[i] - mw), ww += (w[i] - mw) * (w[i] - mw);
      const MatchedScale m = matched_scale(uu, uw, ww);
      L += m.loss / N;
      for (size_t i = 0; i < n; ++i) B[i] = m.alpha * (u[i] - mu) + m.beta * (u[i] - mu - w[i] + mw);
    }
    if (!grad) continue;
    for (double& b : B) b *= 2 / N;
    const std::vector<double> dE = blur(B, W, H, k);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = size_t(y) * W + x;
        if (M0[i] != 2) continue;
        auto ax = [&](size_t j) { return dE[j] * cx[j]; };
        auto ay = [&](size_t j) { return dE[j] * cy[j]; };
        double dS = 0;
        if (x > 0) dS += 0.5 * ax(i - 1);
        if (x + 1 < W) dS -= 0.5 * ax(i + 1);
        if (y > 0) dS += 0.5 * ay(i - W);
        if (y + 1 < H) dS -= 0.5 * ay(i + W);
        if (dS == 0) continue;
        glm::dvec2 q;
        Mat2x14 J;
        project(params, back_project(cfg.K_rgb, x, y, p.depth[i]), q, &J);
        for (int c = 0; c < kNumParams; ++c) (*grad)[size_t(c)] += dS * (Su[i] * J[0][c] + Sv[i] * J[1][c]);
      }
  }
  return L;
}

}  // namespace heatnet::calib
