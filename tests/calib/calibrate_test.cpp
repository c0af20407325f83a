// The calibrator end to end on a smooth synthetic scene (a thermal field of sinusoids seen by
// the RGB camera through depth, as in loss_test): from a perturbed guess, Adam on the GPU loss
// must bring the mean reprojection error well down. The synthetic-world accuracy experiment is
// `heatnet calib-experiment` (minutes, not a unit test).
#include <catch2/catch.hpp>
#include <cmath>

#include "heatnet/calib/calibrator.hpp"
#include "heatnet/gpu/device.hpp"

using namespace heatnet;
using namespace heatnet::calib;

namespace {

double field(double u, double v, int k) {
  return std::sin(0.21 * u + 0.7 * k) + 0.8 * std::cos(0.17 * v - 0.03 * u + k) + 0.5 * std::sin(0.3 * (u + v));
}

double mean_reprojection(const ThermalParams& a, const ThermalParams& b, const Pinhole& K, const std::vector<LossPair>& pairs) {
  double sum = 0;
  long long n = 0;
  for (const auto& p : pairs)
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) {
        const float d = p.depth[size_t(y) * p.width + x];
        glm::dvec2 qa, qb;
        if (!(d > 0) || !project(a, back_project(K, x, y, d), qa) || !project(b, back_project(K, x, y, d), qb)) continue;
        sum += glm::length(qa - qb);
        ++n;
      }
  return sum / double(n);
}
struct SmoothScene {
  Pinhole K;
  ThermalParams truth, init;
  std::vector<LossPair> pairs;
};

// Six pairs of sinusoid fields seen through smooth depth, and a guess 1 degree, 2% and 1.5 px off.
SmoothScene smooth_scene() {
  const int W = 96, H = 72, Wt = 80, Ht = 64;
  SmoothScene sc;
  sc.K = Pinhole{86, 86, (W - 1) / 2.0, (H - 1) / 2.0};
  const Pinhole& K = sc.K;
  ThermalParams& truth = sc.truth;
  truth.fx = 64;
  truth.fy = 64.5;
  truth.cx = Wt / 2.0 - 0.7;
  truth.cy = Ht / 2.0 + 0.4;
  truth.xi = {-0.06, 0.002, 0.013, 0.02, -0.035, 0.01};
  for (int k = 0; k < 6; ++k) {
    std::vector<float> th(size_t(Wt) * Ht), grey(size_t(W) * H), depth(size_t(W) * H);
    for (int y = 0; y < Ht; ++y)
      for (int x = 0; x < Wt; ++x) th[size_t(y) * Wt + x] = float(22300 + 200 * field(x, y, k));
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = size_t(y) * W + x;
        depth[i] = float(4 + 2 * std::sin(0.05 * x + k) + 1.5 * std::cos(0.07 * y - k));
        glm::dvec2 q;
        project(truth, back_project(K, x, y, depth[i]), q);
        grey[i] = float(0.5 + 0.2 * field(q.x, q.y, k));
      }
    sc.pairs.push_back(make_loss_pair(grey, depth, W, H, th, Wt, Ht, K.fx / truth.fx));
  }
  ThermalParams& init = sc.init;
  init = truth;
  Pose T = truth.pose();
  T.R = exp_so3(glm::dvec3(0.6, -0.5, 0.62) * (1.0 * 3.14159265358979 / 180)) * T.R;
  init.xi = log_se3(T);
  init.fx *= 1.02;
  init.fy *= 1.02;
  init.cx += 1.5;
  init.cy -= 1.5;
  return sc;
}

// One L-BFGS stage of `steps` on the smooth scene: 4 pairs a pass (6 pairs: chunks of 4 and 2,
// weighted by their sizes), a 21-tap blur (an image of 96 columns).
CalibOptions lbfgs_on_smooth_scene(const SmoothScene& sc, int steps) {
  CalibOptions o;
  o.stages = {Stage{0, steps, 1, 1.0}};
  o.stages[0].lbfgs = true;
  o.batch = 4;
  o.loss.K_rgb = sc.K;
  o.loss.blur_taps = 21;
  return o;
}

}  // namespace

TEST_CASE("calibrator: Adam on the GPU loss recovers a perturbed calibration of a smooth scene") {
  const SmoothScene sc = smooth_scene();
  const Pinhole& K = sc.K;
  const auto& pairs = sc.pairs;
  const ThermalParams &truth = sc.truth, &init = sc.init;
  CalibOptions o;
  o.stages = {Stage{0, 300, 100, 4.0}};
  o.batch = 3;
  o.loss.K_rgb = K;
  o.loss.blur_taps = 21;  // an image of 96 columns: the 51-tap aperture would span half of it
  const CalibRun r = calibrate(gpu::Device::global(), pairs, init, o);
  const double before = mean_reprojection(init, truth, K, pairs), after = mean_reprojection(r.params, truth, K, pairs);
  WARN("smooth scene: reprojection " << before << " px -> " << after << " px in " << r.iterations << " iterations, "
                                     << r.seconds << " s");
  CHECK(r.iterations == 300);
  CHECK(after < 0.3 * before);
  const auto& c = r.loss_curve;
  double first = 0, last = 0;
  for (int i = 0; i < 10; ++i) first += c[size_t(i)], last += c[c.size() - 10 + size_t(i)];
  CHECK(last < first);
}

TEST_CASE("calibrator: an L-BFGS stage on all pairs recovers the smooth scene's calibration in few steps") {
  const SmoothScene sc = smooth_scene();
  const CalibOptions o = lbfgs_on_smooth_scene(sc, 25);
  const CalibRun r = calibrate(gpu::Device::global(), sc.pairs, sc.init, o);
  const double before = mean_reprojection(sc.init, sc.truth, sc.K, sc.pairs);
  const double after = mean_reprojection(r.params, sc.truth, sc.K, sc.pairs);
  WARN("smooth scene, L-BFGS: reprojection " << before << " px -> " << after << " px in " << r.iterations << " steps, "
                                             << r.seconds << " s");
  CHECK(r.iterations == 25);
  CHECK(after < 0.1 * before);
  // Every accepted step lowers the full loss: the curve never rises.
  for (size_t i = 1; i < r.loss_curve.size(); ++i) CHECK(r.loss_curve[i] <= r.loss_curve[i - 1]);
}

TEST_CASE("calibrator: a newton stage through the GPU loss recovers the smooth scene in 8 steps") {
  const SmoothScene sc = smooth_scene();
  CalibOptions o = lbfgs_on_smooth_scene(sc, 8);
  const CalibRun l = calibrate(gpu::Device::global(), sc.pairs, sc.init, o);
  o.stages[0].newton = true;
  const CalibRun n = calibrate(gpu::Device::global(), sc.pairs, sc.init, o);
  const double before = mean_reprojection(sc.init, sc.truth, sc.K, sc.pairs);
  const double after_n = mean_reprojection(n.params, sc.truth, sc.K, sc.pairs);
  const double after_l = mean_reprojection(l.params, sc.truth, sc.K, sc.pairs);
  WARN("smooth scene, 8 steps: reprojection " << before << " px -> newton " << after_n << " px, plain L-BFGS " << after_l
                                              << " px");
  // This scene has no long valley, so both reach its floor (about 0.2 px, the 25-step L-BFGS
  // test's); the newton stage must get there through the measured Hessian too.
  CHECK(n.iterations == 8);
  CHECK(after_n < 0.1 * before);
  CHECK(after_n < 1.5 * after_l);
  for (size_t i = 1; i < n.loss_curve.size(); ++i) CHECK(n.loss_curve[i] <= n.loss_curve[i - 1]);
}

TEST_CASE("calibrator: an L-BFGS stage with max_pairs uses the first pairs only") {
  const SmoothScene sc = smooth_scene();
  CalibOptions o = lbfgs_on_smooth_scene(sc, 4);
  o.stages[0].max_pairs = 3;
  const CalibRun capped = calibrate(gpu::Device::global(), sc.pairs, sc.init, o);
  const std::vector<LossPair> first(sc.pairs.begin(), sc.pairs.begin() + 3);
  o.stages[0].max_pairs = 0;
  const CalibRun on_first = calibrate(gpu::Device::global(), first, sc.init, o);
  const CalibRun on_all = calibrate(gpu::Device::global(), sc.pairs, sc.init, o);
  CHECK(capped.params.to_vector() == on_first.params.to_vector());  // deterministic: the same bits
  CHECK(capped.params.to_vector() != on_all.params.to_vector());
}

namespace {

// 240 Adam iterations on the smooth scene, halved every 80, with one option set by `with`;
// returns the reprojection error before and after.
std::pair<double, double> adam_on_smooth_scene(bool CalibOptions::*with) {
  const SmoothScene sc = smooth_scene();
  CalibOptions o;
  o.stages = {Stage{0, 240, 80, 4.0}};
  o.batch = 3;
  o.loss.K_rgb = sc.K;
  o.loss.blur_taps = 21;
  o.*with = true;
  const CalibRun r = calibrate(gpu::Device::global(), sc.pairs, sc.init, o);
  CHECK(r.iterations == 240);
  return {mean_reprojection(sc.init, sc.truth, sc.K, sc.pairs), mean_reprojection(r.params, sc.truth, sc.K, sc.pairs)};
}

}  // namespace

TEST_CASE("calibrator: Adam in the optical-axis coordinates recovers the smooth scene") {
  const auto [before, after] = adam_on_smooth_scene(&CalibOptions::axis_coordinates);
  WARN("smooth scene, axis coordinates: reprojection " << before << " px -> " << after << " px");
  CHECK(after < 0.3 * before);
}

TEST_CASE("calibrator: with a fixed support, renewed at every halving, Adam still recovers the smooth scene") {
  // The support is rebuilt twice, at iterations 80 and 160.
  const auto [before, after] = adam_on_smooth_scene(&CalibOptions::fixed_support);
  WARN("smooth scene, fixed support: reprojection " << before << " px -> " << after << " px");
  CHECK(after < 0.3 * before);
}
