// The fixed support (calib/view_support.hpp): which pixels stay, and that fixing them removes
// the loss's pull towards shorter focal lengths when the thermal camera sees less than the RGB.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "heatnet/calib/view_support.hpp"
#include "heatnet/gpu/device.hpp"

using namespace heatnet;
using namespace heatnet::calib;

namespace {

constexpr int W = 120, H = 80, Wt = 80, Ht = 60;
const Pinhole K{200, 200, (W - 1) / 2.0, (H - 1) / 2.0};

// A slanted wall, a hole without depth, and a thermal camera with a narrower view than the
// RGB one (40 / 150 < 60 / 200), a little rotated, with distortion.
LossPair wall_pair(ThermalParams& p) {
  p.fx = p.fy = 150;
  p.cx = (Wt - 1) / 2.0 + 1.3;
  p.cy = (Ht - 1) / 2.0 - 0.8;
  p.xi = {-0.06, 0.01, 0.0, 0.004, -0.01, 0.02};
  p.dist = {-0.2, 0.05, 0.001, -0.001};
  LossPair pair;
  pair.width = W, pair.height = H, pair.thermal_width = Wt, pair.thermal_height = Ht;
  pair.depth.resize(size_t(W) * H);
  pair.rgb_edge.resize(size_t(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      const bool hole = x >= 30 && x < 40 && y >= 10 && y < 20;
      pair.depth[i] = hole ? 0.0f : float(8 + 0.05 * x);
      pair.rgb_edge[i] = hole ? 0.0f : float(1 + 0.01 * x + 0.02 * y);
    }
  return pair;
}

}  // namespace

TEST_CASE("view support: keeps exactly the pixels landing at least the margin inside the thermal image") {
  ThermalParams p;
  const LossPair pair = wall_pair(p);
  for (double margin : {0.0, 2.0, 5.5}) {
    const LossPair s = within_view(pair, K, p, margin);
    int kept = 0, dropped = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = size_t(y) * W + x;
        INFO("margin " << margin << " x " << x << " y " << y);
        if (!(pair.depth[i] > 0)) {
          CHECK(s.depth[i] == 0.0f);
          CHECK(s.rgb_edge[i] == 0.0f);
          continue;
        }
        glm::dvec2 q;
        REQUIRE(project(p, back_project(K, x, y, pair.depth[i]), q));
        const bool inside = q.x >= margin && q.y >= margin && q.x <= Wt - 1 - margin && q.y <= Ht - 1 - margin;
        if (inside) {
          CHECK(s.depth[i] == pair.depth[i]);
          // An edge is kept where its four neighbours kept their depth too.
          const bool rim = x == 0 || y == 0 || x + 1 == W || y + 1 == H ||
                           !(s.depth[i - 1] > 0 && s.depth[i + 1] > 0 && s.depth[i - W] > 0 && s.depth[i + W] > 0);
          CHECK(s.rgb_edge[i] == (rim ? 0.0f : pair.rgb_edge[i]));
          ++kept;
        } else {
          CHECK(s.depth[i] == 0.0f);
          CHECK(s.rgb_edge[i] == 0.0f);
          ++dropped;
        }
      }
    // The RGB view is wider than the thermal one: both sets are large.
    CHECK(kept > W * H / 2);
    CHECK(dropped > W * H / 20);
  }
}

namespace {

double field(double u, double v, int k) {
  return std::sin(0.12 * u + 0.7 * k) + 0.8 * std::cos(0.1 * v - 0.03 * u + k) + 0.5 * std::sin(0.15 * (u + v));
}

// Pairs of a thermal sinusoid field seen by an RGB camera whose view is wider than the thermal
// one (48 / 86 > 40 / 80), through smooth depth: every pixel inside matches perfectly at the
// truth, every pixel outside only has its bare RGB edge.
std::vector<LossPair> narrow_thermal_pairs(const Pinhole& Kr, const ThermalParams& truth) {
  const int Wr = 96, Hr = 72, Wth = 80, Hth = 64;
  std::vector<LossPair> pairs;
  for (int k = 0; k < 4; ++k) {
    std::vector<float> th(size_t(Wth) * Hth), grey(size_t(Wr) * Hr), depth(size_t(Wr) * Hr);
    for (int y = 0; y < Hth; ++y)
      for (int x = 0; x < Wth; ++x) th[size_t(y) * Wth + x] = float(22300 + 200 * field(x, y, k));
    for (int y = 0; y < Hr; ++y)
      for (int x = 0; x < Wr; ++x) {
        const size_t i = size_t(y) * Wr + x;
        depth[i] = float(5 + 1.5 * std::sin(0.05 * x + k) + std::cos(0.07 * y - k));
        glm::dvec2 q;
        project(truth, back_project(Kr, x, y, depth[i]), q);
        grey[i] = float(0.5 + 0.2 * field(q.x, q.y, k));
      }
    pairs.push_back(make_loss_pair(grey, depth, Wr, Hr, th, Wth, Hth, Kr.fx / truth.fx));
  }
  return pairs;
}

}  // namespace

TEST_CASE("view support: with the support fixed, the loss's minimum along the focal length sits at the truth") {
  const Pinhole Kr{86, 86, 47.5, 35.5};
  ThermalParams truth;
  truth.fx = truth.fy = 80;
  truth.cx = 39.5;
  truth.cy = 31.5;
  truth.xi = {-0.06, 0.002, 0.01, 0.01, -0.02, 0.005};
  const std::vector<LossPair> pairs = narrow_thermal_pairs(Kr, truth);
  LossConfig cfg;
  cfg.K_rgb = Kr;
  cfg.blur_taps = 21;
  cfg.blur_sigma = 3;
  // Centred: a fixed edge scale has its own pull on the focal length (calib/loss.hpp).
  cfg.edge_scale = EdgeScale::Centred;
  // The double loss along fx = fy = truth * (1 + a): where is it lowest?
  const auto lowest = [&](bool fixed) {
    std::vector<LossPair> used;
    for (const LossPair& p : pairs) used.push_back(fixed ? within_view(p, Kr, truth, 2.0) : p);
    std::vector<const LossPair*> ptrs;
    for (const LossPair& p : used) ptrs.push_back(&p);
    const double step = 0.002;
    std::vector<double> L;
    for (int i = -20; i <= 20; ++i) {
      ThermalParams q = truth;
      q.fx *= 1 + step * i;
      q.fy *= 1 + step * i;
      L.push_back(loss_reference(ptrs, q, cfg));
    }
    // The lowest sample, refined by the parabola through it and its neighbours.
    const size_t m = size_t(std::min_element(L.begin(), L.end()) - L.begin());
    double off = double(m) - 20;
    if (m > 0 && m + 1 < L.size()) off += 0.5 * (L[m - 1] - L[m + 1]) / (L[m - 1] - 2 * L[m] + L[m + 1]);
    return step * off;
  };
  const double free_support = lowest(false), fixed_support = lowest(true);
  WARN("focal length at the lowest loss: " << 100 * free_support << "% (free support), " << 100 * fixed_support
                                           << "% (fixed support)");
  // Measured: -3.2% free, +0.17% fixed (what is left is the bilinear sampling of the field).
  CHECK(free_support < -0.015);  // the pull: pixels drawn into the thermal view lower the loss
  CHECK(std::abs(fixed_support) < 0.0025);
}

TEST_CASE("view support: pairs rebuilt in place are uploaded again after forget_uploads") {
  const Pinhole Kr{86, 86, 47.5, 35.5};
  ThermalParams truth;
  truth.fx = truth.fy = 80;
  truth.cx = 39.5;
  truth.cy = 31.5;
  std::vector<LossPair> pairs = narrow_thermal_pairs(Kr, truth);
  LossConfig cfg;
  cfg.K_rgb = Kr;
  cfg.blur_taps = 21;
  ThermalParams off = truth;
  off.fx *= 1.01;
  GpuLoss loss(gpu::Device::global(), pairs[0].width, pairs[0].height, pairs[0].thermal_width, pairs[0].thermal_height,
               int(pairs.size()), cfg);
  const double before = loss_over_pairs(loss, pairs, int(pairs.size()), off);
  for (LossPair& p : pairs) p = within_view(p, Kr, truth, 6.0);  // in place: the same addresses
  GpuLoss fresh(gpu::Device::global(), pairs[0].width, pairs[0].height, pairs[0].thermal_width, pairs[0].thermal_height,
                int(pairs.size()), cfg);
  const double expected = loss_over_pairs(fresh, pairs, int(pairs.size()), off);
  // Without forgetting, the cache by address keeps the old images.
  CHECK(loss_over_pairs(loss, pairs, int(pairs.size()), off) == before);
  loss.forget_uploads();
  CHECK(loss_over_pairs(loss, pairs, int(pairs.size()), off) == expected);
  CHECK(expected != before);
}
