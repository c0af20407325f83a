// The calibrator end to end on the tiny synthetic world (a reduced accuracy experiment; the
// full one is `heatnet calib-experiment`): from a guess 1 degree, 2 cm, 2% and 3 px off, a short
// coarse-to-fine run with true depth must bring the reprojection error well down.
#include <catch2/catch.hpp>
#include <cmath>

#include "heatnet/calib/calibrator.hpp"
#include "heatnet/calib/drive.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/synth/rig.hpp"
#include "heatnet/synth/synth.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;
using namespace heatnet::calib;
namespace fs = std::filesystem;

namespace {
double mean_reprojection(const ThermalParams& a, const ThermalParams& b, const Pinhole& K, const std::vector<LossPair>& pairs) {
  double sum = 0;
  long long n = 0;
  for (const auto& p : pairs)
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) {
        const float d = p.depth[size_t(y) * p.width + x];
        glm::dvec2 qa, qb;
        if (!(d > 0) || !project(a, back_project(K, x, y, d), qa) || !project(b, back_project(K, x, y, d), qb)) continue;
        if (!(qb.x >= 0 && qb.x <= p.thermal_width - 1 && qb.y >= 0 && qb.y <= p.thermal_height - 1)) continue;
        sum += glm::length(qa - qb);
        ++n;
      }
  return sum / double(n);
}
}  // namespace

TEST_CASE("calibrator: a short coarse-to-fine run on the tiny world reduces the reprojection error") {
  test::TempDir tmp("calibrun");
  synth::SynthOptions so;
  so.out = tmp.path;
  so.preset = "tiny";
  so.seed = 4;
  so.threads = 2;
  synth::run_synth(so);
  const synth::Rig rig = synth::read_rig_json(tmp.path / "calibration.json");
  ThermalParams truth;
  truth.xi = log_se3(rig.thermal_from_left);
  truth.fx = rig.thermal.fx;
  truth.fy = rig.thermal.fy;
  truth.cx = rig.thermal.cx;
  truth.cy = rig.thermal.cy;
  truth.dist = rig.thermal.dist;
  Pose T = truth.pose();
  T.R = exp_so3(glm::dvec3(0.6, -0.5, 0.62) * (1.0 * 3.14159265358979 / 180)) * T.R;
  T.t += glm::dvec3(0.012, -0.01, 0.012);
  ThermalParams init = truth;
  init.xi = log_se3(T);
  init.fx *= 1.02;
  init.fy *= 1.02;
  init.cx += 3;
  init.cy -= 3;
  init.dist = {0, 0, 0, 0};
  RigFile rf;
  rf.K_rgb = {rig.left.fx, rig.left.fy, rig.left.cx, rig.left.cy};
  rf.baseline_m = rig.baseline();
  rf.thermal_width = rig.thermal.width;
  rf.thermal_height = rig.thermal.height;
  rf.initial = init;
  const auto pairs = load_pairs({tmp.path / "freiburg" / "train"}, rf, DepthSource::Files, 600, 1);
  REQUIRE(pairs.size() == 6);
  CalibOptions o;
  o.stages = {Stage{1, 150, 50, 1.0}, Stage{0, 100, 40, 0.25}};
  o.batch = 3;
  o.loss.K_rgb = rf.K_rgb;
  const CalibRun r = calibrate(gpu::Device::global(), pairs, init, o);
  const double before = mean_reprojection(init, truth, rf.K_rgb, pairs), after = mean_reprojection(r.params, truth, rf.K_rgb, pairs);
  WARN("tiny world: reprojection " << before << " px -> " << after << " px, " << r.seconds << " s for " << r.iterations
                                   << " iterations");
  CHECK(r.iterations == 250);
  CHECK(after < 0.35 * before);
  // Within the last (full-resolution) stage the loss falls.
  const auto& c = r.loss_curve;
  double first = 0, last = 0;
  for (int i = 0; i < 10; ++i) first += c[c.size() - 100 + size_t(i)], last += c[c.size() - 10 + size_t(i)];
  CHECK(last < first);
}
