// The calibrator's L-BFGS on functions with known minima, the stage-list schedule syntax and the
// auto schedule.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <sstream>

#include "heatnet/calib/curvature.hpp"
#include "heatnet/calib/lbfgs.hpp"
#include "heatnet/calib/calibrator.hpp"
#include "heatnet/error.hpp"

using namespace heatnet;
using namespace heatnet::calib;

TEST_CASE("lbfgs: an ill-conditioned, rotated quadratic (condition 1e4) to its minimum") {
  // f = sum_i lambda_i (q_i . (x - c))^2 with an orthonormal q from Gram-Schmidt on random rows.
  std::array<ParamVec, kNumParams> q{};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < kNumParams; ++i) {
    for (int k = 0; k < kNumParams; ++k) q[size_t(i)][size_t(k)] = u(rng);
    for (int j = 0; j < i; ++j) {
      double d = 0;
      for (int k = 0; k < kNumParams; ++k) d += q[size_t(i)][size_t(k)] * q[size_t(j)][size_t(k)];
      for (int k = 0; k < kNumParams; ++k) q[size_t(i)][size_t(k)] -= d * q[size_t(j)][size_t(k)];
    }
    double n = 0;
    for (double v : q[size_t(i)]) n += v * v;
    for (double& v : q[size_t(i)]) v /= std::sqrt(n);
  }
  ParamVec c;
  for (int k = 0; k < kNumParams; ++k) c[size_t(k)] = 0.3 * k - 2;
  const auto f = [&](const ParamVec& x, ParamVec& g) {
    double value = 0;
    g.fill(0);
    for (int i = 0; i < kNumParams; ++i) {
      const double lambda = std::pow(1e4, double(i) / (kNumParams - 1));
      double p = 0;
      for (int k = 0; k < kNumParams; ++k) p += q[size_t(i)][size_t(k)] * (x[size_t(k)] - c[size_t(k)]);
      value += lambda * p * p;
      for (int k = 0; k < kNumParams; ++k) g[size_t(k)] += 2 * lambda * p * q[size_t(i)][size_t(k)];
    }
    return value;
  };
  ParamVec g;
  const double start = f(ParamVec{}, g);
  LbfgsOptions o;
  o.iterations = 40;
  const LbfgsResult r = minimise_lbfgs(f, ParamVec{}, o);
  INFO("steps " << r.steps << " evaluations " << r.evaluations << " value " << r.value);
  CHECK(r.value < 1e-12 * start);
  for (int k = 0; k < kNumParams; ++k) CHECK(std::abs(r.x[size_t(k)] - c[size_t(k)]) < 1e-5);
  CHECK(r.evaluations <= 2 * 40 + 1 + 12);
}

TEST_CASE("lbfgs: the extended Rosenbrock function's curved valley to (1, ..., 1)") {
  const auto f = [](const ParamVec& x, ParamVec& g) {
    double value = 0;
    g.fill(0);
    for (int i = 0; i < kNumParams; i += 2) {
      const double a = x[size_t(i)], b = x[size_t(i) + 1], t = b - a * a;
      value += 100 * t * t + (1 - a) * (1 - a);
      g[size_t(i)] += -400 * a * t - 2 * (1 - a);
      g[size_t(i) + 1] += 200 * t;
    }
    return value;
  };
  ParamVec x0;
  for (int i = 0; i < kNumParams; i += 2) x0[size_t(i)] = -1.2, x0[size_t(i) + 1] = 1;
  LbfgsOptions o;
  o.iterations = 300;
  const LbfgsResult r = minimise_lbfgs(f, x0, o);
  CHECK(r.value < 1e-10);
  for (double v : r.x) CHECK(std::abs(v - 1) < 1e-4);
}

TEST_CASE("lbfgs: a flat function takes no step") {
  const auto f = [](const ParamVec&, ParamVec& g) {
    g.fill(0);
    return 3.0;
  };
  ParamVec x0;
  x0.fill(0.5);
  const LbfgsResult r = minimise_lbfgs(f, x0, {});
  CHECK(r.steps == 0);
  CHECK(r.x == x0);
  CHECK(r.value == 3.0);
}

TEST_CASE("calibrator: schedules as stage lists, L-BFGS stages among them, and bad lists refused") {
  const auto s = named_schedule("2:600:200:1,0:100:50:0.25:1:7,lbfgs:0:30:0.5:5", 640);
  REQUIRE(s.size() == 3);
  CHECK((s[0].level == 2 && s[0].iterations == 600 && s[0].halve_every == 200 && s[0].lr_scale == 1 && !s[0].lbfgs));
  CHECK((s[1].blur_sigma == 1 && s[1].blur_taps == 7 && s[1].lr_scale == 0.25));
  CHECK((s[2].lbfgs && s[2].level == 0 && s[2].iterations == 30 && s[2].blur_sigma == 0.5 && s[2].blur_taps == 5));
  CHECK(named_schedule("lbfgs:1:20", 640)[0].blur_sigma == 0);  // the loss config's blur
  const auto named = named_schedule("pyramid-lbfgs", 640);
  REQUIRE(named.size() == 5);
  CHECK((named.back().lbfgs && named.back().level == 0 && named.back().blur_sigma == 0.5 && named.back().blur_taps == 5));
  CHECK((!named[3].lbfgs && named[3].blur_sigma == 1 && named[3].blur_taps == 7));
  for (const char* bad : {"2:600:200", "2:600:x:1", "2:600:200:1:1", "0:10:5:1:1:6", "lbfgs:0", "lbfgs:0:0", "-1:5:5:1",
                          "0:10:5:0", "fast"})
    CHECK_THROWS_AS(named_schedule(bad, 640), UsageError);
}

TEST_CASE("Newton-scaled L-BFGS crosses a narrow valley in a few steps where plain L-BFGS crawls") {
  // A quadratic whose valley runs diagonally between two coordinates, curvature 1e-6 along it
  // and 1 across, plus 12 mildly scaled coordinates: the rotation-principal point valley's shape.
  const double along = 1e-6;
  int calls = 0, calls_at_start = 0;
  ParamVec x0{};
  x0[0] = 1000, x0[1] = 1000;  // far down the valley: u = 1414, v = 0
  for (size_t k = 2; k < x0.size(); ++k) x0[k] = 1;
  const Objective f = [&](const ParamVec& x, ParamVec& g) {
    ++calls;
    calls_at_start += x == x0;
    const double u = (x[0] + x[1]) / std::sqrt(2.0), v = (x[0] - x[1]) / std::sqrt(2.0);
    double L = 0.5 * (along * u * u + v * v);
    const double du = along * u, dv = v;
    g[0] = (du + dv) / std::sqrt(2.0);
    g[1] = (du - dv) / std::sqrt(2.0);
    for (size_t k = 2; k < g.size(); ++k) {
      const double c = 1 + 0.1 * double(k);
      L += 0.5 * c * x[k] * x[k];
      g[k] = c * x[k];
    }
    return L;
  };
  ParamVec g{};
  const double start = f(x0, g);
  LbfgsOptions o;
  o.iterations = 5;
  const LbfgsResult plain = minimise_lbfgs(f, x0, o);
  calls = calls_at_start = 0;
  const LbfgsResult scaled = minimise_newton_scaled(f, x0, 1.0, o);
  // Every call counted, and the start measured once (the Hessian's, reused by L-BFGS).
  CHECK(calls == scaled.evaluations);
  CHECK(calls_at_start == 1);
  ParamVec gs{};
  CHECK(scaled.value < 1e-9 * start);
  CHECK(std::abs(scaled.x[0]) < 1e-3);
  CHECK(scaled.evaluations > kNumParams);  // the Hessian's evaluations are counted
  CHECK(plain.value > 1e3 * scaled.value);  // what the scaling buys
  CHECK(f(scaled.x, gs) == Approx(scaled.value));
}

TEST_CASE("newton stages parse like lbfgs stages") {
  const auto s = named_schedule("newton:1:20:0.5:5,lbfgs:0:4", 640);
  REQUIRE(s.size() == 2);
  CHECK(s[0].lbfgs);
  CHECK(s[0].newton);
  CHECK(s[0].level == 1);
  CHECK(s[0].iterations == 20);
  CHECK(s[0].blur_taps == 5);
  CHECK(s[1].lbfgs);
  CHECK_FALSE(s[1].newton);
  CHECK_THROWS_AS(named_schedule("newton:1", 640), UsageError);
  const auto pn = named_schedule("pyramid-newton", 640), pl = named_schedule("pyramid-lbfgs", 640);
  REQUIRE(pn.size() == pl.size());
  CHECK((pn.back().newton && pn.back().lbfgs && !pl.back().newton));
  CHECK((pn.back().iterations == pl.back().iterations && pn.back().blur_sigma == pl.back().blur_sigma));
}

namespace {

// "L:ITERS:HALVE:LR[:SIGMA:TAPS]" / "newton:L:STEPS:SIGMA:TAPS" of a stage, to compare schedules as text.
std::string stage_text(const Stage& st) {
  std::ostringstream o;
  if (st.newton) o << "newton:" << st.level << ':' << st.iterations;
  else o << st.level << ':' << st.iterations << ':' << st.halve_every << ':' << st.lr_scale;
  if (st.blur_sigma > 0) o << ':' << st.blur_sigma << ':' << st.blur_taps;
  return o.str();
}

std::string schedule_text(const std::vector<Stage>& s) {
  std::string out;
  for (const Stage& st : s) out += (out.empty() ? "" : ",") + stage_text(st);
  return out;
}

}  // namespace

TEST_CASE("the auto schedule: pyramid-newton on a 160-pixel camera, two levels deeper on a 640-pixel one") {
  const auto small = named_schedule("auto", 160);
  CHECK(schedule_text(small) == schedule_text(named_schedule("pyramid-newton", 160)));
  CHECK(schedule_text(small) == "2:600:200:1,1:500:170:0.5,0:150:50:0.25,0:500:125:0.5:1:7,newton:0:40:0.5:5");
  // The stages measured at 640x512 (ARCHITECTURE.md, calibration).
  const auto full = named_schedule("auto", 640);
  CHECK(schedule_text(full) ==
        "4:600:200:1,3:500:170:0.5,2:150:50:0.25,2:500:125:0.5:1:7,newton:2:20:0.5:5,newton:1:10:0.75:5,newton:0:6:1:11");
  for (const Stage& st : full) CHECK(st.max_pairs == (st.newton ? 160 : 0));
  CHECK(named_schedule("auto", 320).front().level == 3);
  CHECK(named_schedule("auto", 320).back().level == 0);
  CHECK(named_schedule("auto", 40).front().level == 0);
  CHECK(named_schedule("auto", 4000).front().level == 4);  // the deepest level a stage may have
  int total = 0;
  const auto rescaled = named_schedule("auto", 640, 200);
  for (const Stage& st : rescaled) total += st.iterations;
  CHECK(std::abs(total - 200) <= int(rescaled.size()));  // --iterations rescales it like any other (each stage rounded)
  CHECK_THROWS_AS(named_schedule("auto", 0), UsageError);
}
