// L-BFGS (Nocedal and Wright, algorithm 7.4: the two-loop recursion) with a backtracking
// Armijo line search and one secant refinement of the accepted step. Pairs that fail the curvature condition s.y > 0 are not stored, so
// the implied inverse Hessian stays positive definite.
#include "heatnet/calib/lbfgs.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

namespace heatnet::calib {

namespace {

double dot(const ParamVec& a, const ParamVec& b) {
  double s = 0;
  for (int k = 0; k < kNumParams; ++k) s += a[size_t(k)] * b[size_t(k)];
  return s;
}

struct Pair {
  ParamVec s, y;
  double rho;
};

// -H g by the two-loop recursion, H0 = gamma I with gamma = s.y / y.y of the newest pair.
ParamVec search_direction(const std::deque<Pair>& mem, const ParamVec& g) {
  ParamVec q = g;
  std::vector<double> alpha(mem.size());
  for (size_t i = mem.size(); i-- > 0;) {
    alpha[i] = mem[i].rho * dot(mem[i].s, q);
    for (int k = 0; k < kNumParams; ++k) q[size_t(k)] -= alpha[i] * mem[i].y[size_t(k)];
  }
  const double gamma = mem.empty() ? 1.0 : dot(mem.back().s, mem.back().y) / dot(mem.back().y, mem.back().y);
  for (double& v : q) v *= gamma;
  for (size_t i = 0; i < mem.size(); ++i) {
    const double beta = mem[i].rho * dot(mem[i].y, q);
    for (int k = 0; k < kNumParams; ++k) q[size_t(k)] += (alpha[i] - beta) * mem[i].s[size_t(k)];
  }
  for (double& v : q) v = -v;
  return q;
}

}  // namespace

LbfgsResult minimise_lbfgs(const Objective& f, const ParamVec& x0, const LbfgsOptions& o) {
  LbfgsResult r;
  r.x = x0;
  ParamVec g{};
  r.value = f(r.x, g);
  r.evaluations = 1;
  std::deque<Pair> mem;
  for (int it = 0; it < o.iterations; ++it) {
    ParamVec d = search_direction(mem, g);
    double slope = dot(g, d);
    if (!(slope < 0)) {  // not a descent direction (rounding): restart from the gradient
      mem.clear();
      d = search_direction(mem, g);
      slope = dot(g, d);
      if (!(slope < 0)) break;
    }
    double step = 1;
    if (mem.empty() && !o.newton_scaled) {  // first step (or a restart): unit length in the largest coordinate
      double big = 0;
      for (double v : d) big = std::max(big, std::abs(v));
      step = big > 0 ? 1 / big : 0;
    }
    bool accepted = false;
    ParamVec x_new{}, g_new{};
    double f_new = 0;
    for (int b = 0; b <= o.max_backtracks && step > 0; ++b, step *= 0.5) {
      for (int k = 0; k < kNumParams; ++k) x_new[size_t(k)] = r.x[size_t(k)] + step * d[size_t(k)];
      f_new = f(x_new, g_new);
      ++r.evaluations;
      if (std::isfinite(f_new) && f_new <= r.value + o.armijo * step * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    // One secant step on the directional derivative: exact on a quadratic. Unit steps alone
    // leave limited-memory BFGS crawling on ill-conditioned problems (a condition-1e4
    // quadratic in 14 variables: 0.04 of the way after 100 steps against 1e-16 after 20).
    const double slope_new = dot(g_new, d);
    if (std::abs(slope_new) > 0.1 * std::abs(slope)) {
      const double step2 = step * slope / (slope - slope_new);
      if (std::isfinite(step2) && step2 > 0 && step2 < 1e3 * step) {
        ParamVec x2{}, g2{};
        for (int k = 0; k < kNumParams; ++k) x2[size_t(k)] = r.x[size_t(k)] + step2 * d[size_t(k)];
        const double f2 = f(x2, g2);
        ++r.evaluations;
        if (std::isfinite(f2) && f2 < f_new) x_new = x2, g_new = g2, f_new = f2;
      }
    }
    Pair p;
    for (int k = 0; k < kNumParams; ++k) {
      p.s[size_t(k)] = x_new[size_t(k)] - r.x[size_t(k)];
      p.y[size_t(k)] = g_new[size_t(k)] - g[size_t(k)];
    }
    const double sy = dot(p.s, p.y);
    if (sy > 1e-12 * std::sqrt(dot(p.s, p.s) * dot(p.y, p.y))) {
      p.rho = 1 / sy;
      mem.push_back(p);
      if (int(mem.size()) > o.memory) mem.pop_front();
    }
    r.x = x_new;
    g = g_new;
    r.value = f_new;
    ++r.steps;
    if (o.progress) o.progress(r.steps, r.value);
  }
  return r;
}

}  // namespace heatnet::calib
