// calibration loss: the double reference's 14 analytic gradients against central finite
// differences of its loss, and the GPU loss and gradients against the reference, on small
// smooth synthetic pairs (a thermal field of sinusoids seen by the RGB camera through depth).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "heatnet/calib/loss.hpp"
#include "heatnet/gpu/device.hpp"

using namespace heatnet;
using namespace heatnet::calib;

namespace {

struct Scene {
  LossConfig cfg;
  ThermalParams truth;
  std::vector<LossPair> pairs;
};

double field(double u, double v, int k) {
  return std::sin(0.31 * u + 0.7 * k) + 0.8 * std::cos(0.23 * v - 0.4 * u * 0.1 + k) + 0.5 * std::sin(0.5 * (u + v));
}

// RGB W x H, thermal Wt x Ht; grey is the thermal field seen through the true calibration.
Scene make_scene(int W, int H, int Wt, int Ht, int n_pairs, uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Scene s;
  s.cfg.K_rgb = {0.9 * W, 0.9 * W, (W - 1) / 2.0, (H - 1) / 2.0};
  s.truth.fx = 0.8 * Wt;
  s.truth.fy = 0.81 * Wt;
  s.truth.cx = Wt / 2.0 - 0.7;
  s.truth.cy = Ht / 2.0 + 0.4;
  s.truth.xi = {-0.06, 0.002, 0.013, 0.02, -0.035, 0.01};
  s.truth.dist = {-0.2, 0.08, 0.002, -0.001};
  for (int k = 0; k < n_pairs; ++k) {
    std::vector<float> th(size_t(Wt) * Ht), grey(size_t(W) * H), depth(size_t(W) * H);
    for (int y = 0; y < Ht; ++y)
      for (int x = 0; x < Wt; ++x) th[size_t(y) * Wt + x] = float(22300 + 200 * field(x, y, k));
    const double a = u(g), b = u(g);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = size_t(y) * W + x;
        depth[i] = float(6 + 2 * std::sin(0.1 * x + a) + 1.5 * std::cos(0.13 * y + b));
        if ((x * 7 + y * 3 + k) % 23 == 0) depth[i] = 0;  // holes
        glm::dvec2 q;
        project(s.truth, back_project(s.cfg.K_rgb, x, y, depth[i] > 0 ? depth[i] : 6.0), q);
        grey[i] = float(0.5 + 0.2 * field(q.x, q.y, k));
      }
    s.pairs.push_back(make_loss_pair(grey, depth, W, H, th, Wt, Ht, s.cfg.K_rgb.fx / s.truth.fx));
  }
  s.cfg.blur_taps = 11;  // small images: a 51-tap blur would span them several times over
  s.cfg.blur_sigma = 2;
  return s;
}

ThermalParams perturbed(const ThermalParams& t) {
  ThermalParams p = t;
  const double d[kNumParams] = {0.01, -0.008, 0.006, 0.012, -0.01, 0.007, 1.1, -0.9, 0.8, -0.6, 0.03, -0.02, 0.001, 0.0015};
  auto v = p.to_vector();
  for (int i = 0; i < kNumParams; ++i) v[size_t(i)] += d[i];
  return ThermalParams::from_vector(v, t.form);
}

std::vector<const LossPair*> ptrs(const Scene& s) {
  std::vector<const LossPair*> out;
  for (const auto& p : s.pairs) out.push_back(&p);
  return out;
}

}  // namespace

const char* name(EdgeScale e) { return e == EdgeScale::Fixed ? "fixed" : e == EdgeScale::Matched ? "matched" : "centred"; }

TEST_CASE("calib loss: reference gradients match central finite differences, both exp forms, every edge scale") {
  for (EdgeScale scale : {EdgeScale::Fixed, EdgeScale::Matched, EdgeScale::Centred})
  for (ExpForm form : {ExpForm::Full, ExpForm::SmallAngle}) {
    INFO("edge scale " << name(scale));
    Scene s = make_scene(40, 30, 34, 28, 2, 5);
    s.truth.form = form;
    s.cfg.edge_scale = scale;
    const ThermalParams p = perturbed(s.truth);
    ParamVec grad;
    const double L = loss_reference(ptrs(s), p, s.cfg, &grad);
    REQUIRE(L > 0);
    REQUIRE(loss_reference(ptrs(s), s.truth, s.cfg) < L);  // the truth fits better
    const double steps[kNumParams] = {1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-7, 1e-7};
    double worst = 0;
    for (int k = 0; k < kNumParams; ++k) {
      auto v = p.to_vector();
      v[size_t(k)] += steps[k];
      const double lp = loss_reference(ptrs(s), ThermalParams::from_vector(v, form), s.cfg);
      v[size_t(k)] -= 2 * steps[k];
      const double lm = loss_reference(ptrs(s), ThermalParams::from_vector(v, form), s.cfg);
      const double fd = (lp - lm) / (2 * steps[k]);
      const double err = std::abs(fd - grad[size_t(k)]) / std::max(std::abs(fd), 1e-12);
      INFO("param " << k << " analytic " << grad[size_t(k)] << " fd " << fd << " rel " << err);
      CHECK(err < 2e-3);
      worst = std::max(worst, err);
    }
    WARN("reference gradient vs central differences (" << name(scale) << "), worst relative error " << worst);
  }
}

TEST_CASE("calib loss: the GPU loss and its 14 gradients match the double reference, every edge scale") {
  for (EdgeScale scale : {EdgeScale::Fixed, EdgeScale::Matched, EdgeScale::Centred}) {
  INFO("edge scale " << name(scale));
  Scene s = make_scene(48, 36, 40, 32, 3, 9);
  s.cfg.edge_scale = scale;
  s.cfg.blur_taps = 51;  // the paper's aperture (wider than the image: the zero border)
  s.cfg.blur_sigma = 3;
  const ThermalParams p = perturbed(s.truth);
  ParamVec gref, ggpu;
  const double Lref = loss_reference(ptrs(s), p, s.cfg, &gref);
  GpuLoss gl(gpu::Device::global(), 48, 36, 40, 32, 3, s.cfg);
  gl.set_batch(ptrs(s));
  const double Lgpu = gl.evaluate(p, &ggpu);
  CHECK(std::abs(Lgpu - Lref) <= 1e-4 * Lref);
  double worst = 0;
  for (int k = 0; k < kNumParams; ++k) {
    const double err = std::abs(ggpu[size_t(k)] - gref[size_t(k)]) / std::max(std::abs(gref[size_t(k)]), 1e-12);
    INFO("param " << k << " gpu " << ggpu[size_t(k)] << " reference " << gref[size_t(k)]);
    CHECK(err < 2e-3);
    worst = std::max(worst, err);
  }
  WARN("GPU loss (" << name(scale) << ") rel error " << std::abs(Lgpu - Lref) / Lref << ", gradients worst relative error " << worst);
  // Deterministic: the same bits again; and a smaller batch after a larger one.
  ParamVec again;
  CHECK(gl.evaluate(p, &again) == Lgpu);
  CHECK(again == ggpu);
  gl.set_batch({&s.pairs[1]});
  ParamVec g1, r1;
  const double L1 = gl.evaluate(p, &g1);
  CHECK(std::abs(L1 - loss_reference({&s.pairs[1]}, p, s.cfg, &r1)) <= 1e-4 * L1);
}
}

TEST_CASE("calib loss: the fast kernels (texel reads, row layout, the blur unrolled at 51 taps) give the flat storage-buffer kernels' loss and gradients") {
  for (int taps : {51, 21}) {
    INFO(taps << " taps");
    Scene s = make_scene(48, 36, 40, 32, 3, 9);
    s.cfg.edge_scale = EdgeScale::Centred;
    s.cfg.blur_taps = taps;
    s.cfg.blur_sigma = 3;
    const ThermalParams p = perturbed(s.truth);
    ParamVec g_fast, g_generic;
    GpuLoss fast(gpu::Device::global(), 48, 36, 40, 32, 3, s.cfg);
    fast.set_batch(ptrs(s));
    const double L_fast = fast.evaluate(p, &g_fast);
    setenv("HEATNET_CALIB_LEGACY", "1", 1);
    GpuLoss generic(gpu::Device::global(), 48, 36, 40, 32, 3, s.cfg);
    unsetenv("HEATNET_CALIB_LEGACY");
    REQUIRE(!generic.fast_kernels());
    if (gpu::Device::global().profile().is_cpu) REQUIRE(fast.fast_kernels());  // else both are the flat ones
    generic.set_batch(ptrs(s));
    const double L_generic = generic.evaluate(p, &g_generic);
    // Same products in the same order; only the compiler's contraction into FMAs may differ.
    CHECK(std::abs(L_fast - L_generic) <= 1e-6 * L_generic);
    for (int k = 0; k < kNumParams; ++k) {
      INFO("param " << k);
      CHECK(std::abs(g_fast[size_t(k)] - g_generic[size_t(k)]) <= 1e-5 * std::max(std::abs(g_generic[size_t(k)]), 1e-9));
    }
    WARN(taps << " taps, fast vs flat kernels: loss " << L_fast << " vs " << L_generic << (L_fast == L_generic ? " (same bits)" : ""));
  }
}

TEST_CASE("calib loss: the blur through ops' vec4 passes gives blur.comp's bits") {
  for (int taps : {51, 21}) {
    for (EdgeScale scale : {EdgeScale::Fixed, EdgeScale::Centred}) {
      INFO(taps << " taps, " << name(scale));
      Scene s = make_scene(48, 36, 40, 32, 3, 11);  // 48 columns: whole vec4 rows
      s.cfg.edge_scale = scale;
      s.cfg.blur_taps = taps;
      s.cfg.blur_sigma = 3;
      const ThermalParams p = perturbed(s.truth);
      GpuLoss vec4_blur(gpu::Device::global(), 48, 36, 40, 32, 3, s.cfg);
      setenv("HEATNET_CALIB_BLUR_LEGACY", "1", 1);
      GpuLoss own_blur(gpu::Device::global(), 48, 36, 40, 32, 3, s.cfg);
      unsetenv("HEATNET_CALIB_BLUR_LEGACY");
      if (gpu::Device::global().profile().is_cpu) REQUIRE(vec4_blur.ops_blur());
      REQUIRE(!own_blur.ops_blur());
      vec4_blur.set_batch(ptrs(s));
      own_blur.set_batch(ptrs(s));
      ParamVec g_vec4, g_own;
      CHECK(vec4_blur.evaluate(p, &g_vec4) == own_blur.evaluate(p, &g_own));
      CHECK(g_vec4 == g_own);
    }
  }
}

TEST_CASE("calib loss pairs: RGB edges are kept only where the pixel and its four neighbours have depth") {
  const Scene s = make_scene(40, 30, 30, 24, 1, 7);
  const LossPair& p = s.pairs[0];
  const int W = p.width, H = p.height;
  size_t kept = 0, rim = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      const auto has = [&](size_t j) { return p.depth[j] > 0; };
      const bool inside = x > 0 && y > 0 && x + 1 < W && y + 1 < H && has(i) && has(i - 1) && has(i + 1) &&
                          has(i - W) && has(i + W);
      INFO("x " << x << " y " << y);
      if (inside) {
        CHECK(p.rgb_edge[i] > 0);
        ++kept;
      } else {
        CHECK(p.rgb_edge[i] == 0);
        rim += has(i) && x > 0 && y > 0 && x + 1 < W && y + 1 < H;
      }
    }
  CHECK(kept > size_t(W * H) / 2);
  CHECK(rim > 20);  // the holes' rims: pixels with depth whose edge is left out
}

// A skyline: depth only below it, the thermal camera a copy of the RGB one. The edges match
// exactly at the truth, so the truth must be the loss's minimum. An RGB edge left on the rim
// of the depth (against the sky) has no thermal counterpart and moves the minimum up.
TEST_CASE("calib loss: at a depth rim the truth is the minimum (no one-sided RGB edge)") {
  const int W = 48, H = 40;
  LossConfig cfg;
  cfg.K_rgb = {40, 40, (W - 1) / 2.0, (H - 1) / 2.0};
  cfg.edge_scale = EdgeScale::Centred;
  cfg.blur_taps = 11;
  cfg.blur_sigma = 2;
  ThermalParams truth;
  truth.fx = truth.fy = 40;
  truth.cx = (W - 1) / 2.0;
  truth.cy = (H - 1) / 2.0;
  truth.xi = {0, 0, 0, 0, 0, 0};
  truth.dist = {0, 0, 0, 0};
  std::vector<float> grey(size_t(W) * H), depth(grey.size()), th(grey.size());
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      const bool sky = y < 14 + 3 * std::sin(0.3 * x);
      depth[i] = sky ? 0.0f : 5.0f;
      grey[i] = float(sky ? 0.1 : 0.6 + 0.1 * std::sin(0.4 * x) * std::cos(0.35 * y));
      th[i] = 22000 + 1000 * grey[i];
    }
  const LossPair pair = make_loss_pair(grey, depth, W, H, th, W, H, 1.0);
  const std::vector<const LossPair*> pairs = {&pair};
  const double at_truth = loss_reference(pairs, truth, cfg);
  for (double d : {-0.3, 0.3}) {
    ThermalParams up = truth, side = truth;
    up.cy += d;
    side.cx += d;
    INFO("offset " << d << ": truth " << at_truth << " cy " << loss_reference(pairs, up, cfg) << " cx "
                   << loss_reference(pairs, side, cfg));
    CHECK(at_truth < 1e-3 * loss_reference(pairs, up, cfg));
    CHECK(at_truth < 1e-3 * loss_reference(pairs, side, cfg));
  }
}

TEST_CASE("calib loss pairs: blur_grey is the separable Gaussian of its sigma, with a replicated border") {
  const int W = 31, H = 23;
  std::vector<float> impulse(size_t(W) * H, 0.0f), flat(impulse.size(), 0.25f);
  impulse[size_t(11) * W + 15] = 1.0f;
  for (double sigma : {0.6, 1.4}) {
    const std::vector<float> b = blur_grey(impulse, W, H, sigma);
    const int r = int(std::ceil(3 * sigma));
    double norm = 0;
    for (int t = -r; t <= r; ++t) norm += std::exp(-0.5 * t * t / (sigma * sigma));
    double err = 0, ref = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const int dx = x - 15, dy = y - 11;
        const double g = std::abs(dx) <= r && std::abs(dy) <= r
                             ? std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma)) / (norm * norm)
                             : 0.0;
        err += (b[size_t(y) * W + x] - g) * (b[size_t(y) * W + x] - g);
        ref += g * g;
      }
    INFO("sigma " << sigma);
    CHECK(std::sqrt(err / ref) < 1e-5);
    for (float v : blur_grey(flat, W, H, sigma)) CHECK(v == Approx(0.25f).epsilon(1e-6));  // the border replicates
  }
  CHECK(blur_grey(impulse, W, H, 0) == impulse);
}
