// Adam over the 14 thermal parameters with the paper's schedule or a coarse-to-fine one
// (calib/calibrator.hpp). Each stage works on its pyramid level: the parameters and K_rgb are
// scaled to it (scale_params, scale_pinhole) and the gradient brought back by the chain rule.
#include "heatnet/calib/calibrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <random>
#include <span>
#include <sstream>
#include <thread>

#include "heatnet/calib/axis_coordinates.hpp"
#include "heatnet/calib/curvature.hpp"
#include "heatnet/calib/lbfgs.hpp"
#include "heatnet/calib/occlusion.hpp"
#include "heatnet/calib/view_support.hpp"
#include "heatnet/error.hpp"

namespace heatnet::calib {

namespace {

// How far inside the thermal image's border a pixel must land to be in the fixed support, in
// the stage's thermal pixels: the loss wants its four neighbours sampled too, and the estimate
// moves a little before the support is rebuilt.
constexpr double kSupportMargin = 2.0;

// The pairs of auto's newton stages: all of a 160-pair small rig; at 640x512 a level-0 pass
// over them takes about half a minute on lavapipe.
constexpr int kNewtonPairs = 160;

// Stages separated by commas: "level:iterations:halve_every:lr_scale[:sigma:taps]" (Adam),
// "lbfgs:level:steps[:sigma:taps]" or "newton:level:steps[:sigma:taps]".
std::vector<Stage> parse_stage_list(const std::string& text) {
  std::vector<Stage> s;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    std::vector<double> f;
    std::stringstream fields(item);
    std::string field;
    const bool newton = item.rfind("newton:", 0) == 0;
    const bool lbfgs = newton || item.rfind("lbfgs:", 0) == 0;
    if (lbfgs) std::getline(fields, field, ':');  // the "lbfgs" or "newton" tag
    while (std::getline(fields, field, ':')) {
      char* end = nullptr;
      f.push_back(std::strtod(field.c_str(), &end));
      if (field.empty() || *end != '\0') throw UsageError("schedule stage '" + item + "': '" + field + "' is not a number");
    }
    if (lbfgs) {
      if (f.size() != 2 && f.size() != 4)
        throw UsageError("schedule stage '" + item + "': want " + (newton ? "newton" : "lbfgs") + ":level:steps[:sigma:taps]");
      f.insert(f.begin() + 2, {1.0, 1.0});  // halving and lr unused
    }
    if (f.size() != 4 && f.size() != 6)
      throw UsageError("schedule stage '" + item + "': want level:iterations:halve_every:lr_scale[:sigma:taps]");
    Stage st{int(f[0]), int(f[1]), int(f[2]), f[3]};
    st.lbfgs = lbfgs;
    st.newton = newton;
    if (f.size() == 6) st.blur_sigma = f[4], st.blur_taps = int(f[5]);
    if (st.level < 0 || st.level > 4 || st.iterations < 1 || st.halve_every < 1 || !(st.lr_scale > 0) ||
        (f.size() == 6 && (!(st.blur_sigma > 0) || st.blur_taps < 1 || st.blur_taps % 2 == 0)))
      throw UsageError("schedule stage '" + item + "': out of range (level 0-4, iterations and halving >= 1, lr > 0, "
                       "sigma > 0, odd taps)");
    s.push_back(st);
  }
  if (s.empty()) throw UsageError("schedule: no stages");
  return s;
}

// d/d(full-resolution f, c) = s * d/d(level f, c) for a level scaled by s.
void to_full_resolution(ParamVec& g, double s) {
  for (int k = 6; k < 10; ++k) g[size_t(k)] *= s;
}

// An L-BFGS stage in the variables x / base_lr (x: the search coordinates), so that a unit in
// each is one Adam step.
ParamVec lbfgs_stage(GpuLoss& loss, std::span<const LossPair> lp, ExpForm form, double s, const Stage& st,
                     int batch, const double* base_lr, const AxisCoordinates& ax, const ParamVec& x,
                     const std::function<void(double)>& on_step) {
  ParamVec z0;
  for (int k = 0; k < kNumParams; ++k) z0[size_t(k)] = x[size_t(k)] / base_lr[k];
  const Objective f = [&](const ParamVec& z, ParamVec& gz) {
    ParamVec xz;
    for (int k = 0; k < kNumParams; ++k) xz[size_t(k)] = z[size_t(k)] * base_lr[k];
    const ThermalParams th = ThermalParams::from_vector(ax.to_params(xz), form);
    const double L = loss_over_pairs(loss, lp, batch, scale_params(th, s), &gz);
    to_full_resolution(gz, s);
    gz = ax.gradient_to_search(gz);
    for (int k = 0; k < kNumParams; ++k) gz[size_t(k)] *= base_lr[k];
    return L;
  };
  LbfgsOptions lo;
  lo.iterations = st.iterations;
  int done = 0;
  lo.progress = [&](int, double L) {
    ++done;
    on_step(L);
  };
  // The Hessian's difference step: one Adam step in every variable.
  const LbfgsResult r = st.newton ? minimise_newton_scaled(f, z0, 1.0, lo) : minimise_lbfgs(f, z0, lo);
  for (; done < st.iterations; ++done) on_step(r.value);  // stopped early: the curve still has every step
  ParamVec out;
  for (int k = 0; k < kNumParams; ++k) out[size_t(k)] = r.x[size_t(k)] * base_lr[k];
  return out;
}

// The "auto" schedule (calibrator.hpp). Its stages were measured on the synthetic rig: the
// 160-pixel one (pyramid-newton, session 8) and the 640-pixel one (the finer levels' newton
// stages, which at full resolution cost all of their pairs' pixels at every step).
std::vector<Stage> auto_schedule(int thermal_width) {
  if (thermal_width < 1) throw UsageError("schedule auto: the thermal width must be known (got " +
                                          std::to_string(thermal_width) + ")");
  const int top = std::clamp(int(std::lround(std::log2(thermal_width / 40.0))), 0, 4);
  const int fine = std::max(0, top - 2);  // the finest Adam level
  const Stage adam[3] = {Stage{0, 600, 200, 1.0}, Stage{0, 500, 170, 0.5}, Stage{0, 150, 50, 0.25}};
  std::vector<Stage> s;
  for (int l = top; l >= fine; --l) {
    s.push_back(adam[top - l]);
    s.back().level = l;
  }
  s.push_back(Stage{fine, 500, 125, 0.5, 1.0, 7});
  const auto newton = [&](int level, int steps, double sigma, int taps) {
    Stage st{level, steps, 1, 1.0, sigma, taps, true, true};
    st.max_pairs = kNewtonPairs;
    s.push_back(st);
  };
  newton(fine, fine == 0 ? 40 : 20, 0.5, 5);
  if (fine == 2) newton(1, 10, 0.75, 5), newton(0, 6, 1.0, 11);
  if (fine == 1) newton(0, 10, 0.75, 5);
  return s;
}

}  // namespace

std::vector<Stage> named_schedule(const std::string& name, int thermal_width, int iterations) {
  std::vector<Stage> s;
  if (name.find(':') != std::string::npos) {
    s = parse_stage_list(name);
  } else if (name == "auto") {
    s = auto_schedule(thermal_width);
  } else if (name == "paper") {
    s = {Stage{0, 8000, 500, 1.0}};
  } else if (name == "pyramid") {
    s = {Stage{2, 600, 200, 1.0}, Stage{1, 500, 170, 0.5}, Stage{0, 150, 50, 0.25}};
  } else if (name == "pyramid-fine") {
    s = {Stage{2, 600, 200, 1.0}, Stage{1, 500, 170, 0.5}, Stage{0, 150, 50, 0.25}, Stage{0, 1000, 250, 0.5, 1.0, 7}};
  } else if (name == "pyramid-lbfgs") {
    s = {Stage{2, 600, 200, 1.0}, Stage{1, 500, 170, 0.5}, Stage{0, 150, 50, 0.25}, Stage{0, 500, 125, 0.5, 1.0, 7},
         Stage{0, 40, 1, 1.0, 0.5, 5, true}};
  } else if (name == "pyramid-newton") {
    s = {Stage{2, 600, 200, 1.0}, Stage{1, 500, 170, 0.5}, Stage{0, 150, 50, 0.25}, Stage{0, 500, 125, 0.5, 1.0, 7},
         Stage{0, 40, 1, 1.0, 0.5, 5, true, true}};
  } else if (name == "pyramid2") {
    s = {Stage{1, 600, 200, 1.0}, Stage{0, 300, 100, 0.5}};
  } else {
    throw UsageError("unknown schedule '" + name +
                     "' (auto, paper, pyramid, pyramid-fine, pyramid-lbfgs, pyramid-newton, pyramid2 or a stage list L:ITERS:HALVE:LR[:SIGMA:TAPS],...)");
  }
  if (iterations > 0) {
    int total = 0;
    for (const Stage& st : s) total += st.iterations;
    for (Stage& st : s) {
      const double f = double(iterations) / total;
      st.iterations = std::max(1, int(std::lround(st.iterations * f)));
      st.halve_every = std::max(1, int(std::lround(st.halve_every * f)));
    }
  }
  return s;
}

CalibRun calibrate(gpu::Device& device, const std::vector<LossPair>& pairs, const ThermalParams& init,
                   const CalibOptions& o) {
  if (pairs.empty()) throw InputError("calibrate: no image pairs");
  if (o.batch < 1) throw UsageError("calibrate: batch must be at least 1");
  const auto t0 = std::chrono::steady_clock::now();
  int total = 0;
  for (const Stage& st : o.stages) {
    if (st.level < 0 || st.iterations < 0 || st.halve_every < 1) throw UsageError("calibrate: bad schedule stage");
    total += st.iterations;
  }
  // The pyramid, one level at a time: pair i halved `level` times, from the full-resolution
  // pair with its occluded pixels left out (and, with the fixed support, within the view).
  // Only the level a stage works on is kept, and only the pairs it uses: at 640x512 a pair's
  // planes take 16 MB at full resolution, and a newton stage uses 160 of the paper's 600.
  // The occluded pixels and the fixed support follow the estimate: with either, a stage's
  // level is rebuilt at its start (and, with the support, at every halving of its step).
  const double focal_ratio = o.loss.K_rgb.fx / init.fx;
  const bool follows_estimate = o.mask_occlusion || o.fixed_support;
  std::vector<LossPair> level_pairs;
  int built_level = -1;
  const auto build_level = [&](const ThermalParams& at, int level, size_t count) {
    level_pairs.resize(count);  // the same count keeps the addresses (forget_uploads then)
    built_level = level;
    // Pairs are independent: one thread per core (the occlusion search is the costly part).
    const size_t threads = std::clamp<size_t>(std::thread::hardware_concurrency(), 1, count);
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> failed(threads);
    for (size_t k = 0; k < threads; ++k)
      pool.emplace_back([&, k] {
        try {
          for (size_t i = k; i < count; i += threads) {
            LossPair p;
            const LossPair* at_level = &pairs[i];
            if (o.mask_occlusion) p = without_occluded(pairs[i], o.loss.K_rgb, at), at_level = &p;
            for (int l = 1; l <= level; ++l) p = downsample(*at_level, focal_ratio), at_level = &p;
            if (o.fixed_support) {
              // The margin is in the stage's own thermal pixels.
              const double s = std::ldexp(1.0, -level);
              p = within_view(*at_level, scale_pinhole(o.loss.K_rgb, s), scale_params(at, s), kSupportMargin);
              at_level = &p;
            }
            level_pairs[i] = at_level == &pairs[i] ? pairs[i] : std::move(p);
          }
        } catch (...) {
          failed[k] = std::current_exception();
        }
      });
    for (std::thread& t : pool) t.join();
    for (const auto& e : failed)
      if (e) std::rethrow_exception(e);
  };
  // A stage's pairs at its level: the input pairs themselves where nothing is left out.
  const auto stage_pairs = [&](const Stage& st, const ThermalParams& at) -> std::span<const LossPair> {
    const size_t count = st.lbfgs && st.max_pairs > 0 ? std::min(pairs.size(), size_t(st.max_pairs)) : pairs.size();
    if (st.level == 0 && !follows_estimate) return {pairs.data(), count};
    if (follows_estimate || built_level != st.level || level_pairs.size() < count) build_level(at, st.level, count);
    return {level_pairs.data(), count};
  };

  const double px = pairs[0].thermal_width / 640.0;
  const double base_lr[kNumParams] = {2e-4, 2e-4, 2e-4, 5e-4, 5e-4, 5e-4, 0.5 * px, 0.5 * px, 0.5 * px, 0.5 * px,
                                      2e-3, 1e-3, 1e-4, 1e-4};
  // The optimiser's variables x: the parameters, or the axis coordinates
  // (calib/axis_coordinates.hpp).
  const AxisCoordinates ax{o.axis_coordinates, init.fx, init.fy};
  ParamVec x = ax.to_search(init.to_vector()), m{}, v{};
  const auto estimate = [&] { return ThermalParams::from_vector(ax.to_params(x), init.form); };
  const double b1 = 0.9, b2 = 0.999, eps = 1e-12;
  long long t = 0;
  std::mt19937_64 rng(o.seed);
  CalibRun run;
  const int batch = std::min<int>(o.batch, int(pairs.size()));
  for (const Stage& st : o.stages) {
    if (st.iterations == 0) continue;
    const std::span<const LossPair> lp = stage_pairs(st, estimate());
    const double s = std::ldexp(1.0, -st.level);
    LossConfig cfg = o.loss;
    cfg.K_rgb = scale_pinhole(o.loss.K_rgb, s);
    if (st.blur_sigma > 0) cfg.blur_sigma = st.blur_sigma, cfg.blur_taps = st.blur_taps;
    if (st.lbfgs) {
      // As many pairs a pass as fit in about 1 GiB of loss planes (16 floats a pixel): with all
      // of them resident, a pass uploads nothing and G*A is blurred once for the stage.
      const uint64_t per_pair = uint64_t(lp[0].width) * lp[0].height * 16 * sizeof(float);
      const int chunk = int(std::clamp<uint64_t>((uint64_t(1) << 30) / per_pair, uint64_t(std::min<size_t>(batch, lp.size())), lp.size()));
      GpuLoss loss(device, lp[0].width, lp[0].height, lp[0].thermal_width, lp[0].thermal_height, chunk, cfg);
      x = lbfgs_stage(loss, lp, init.form, s, st, chunk, base_lr, ax, x, [&](double L) {
        ++t;
        run.loss_curve.push_back(L);
        if (o.progress) o.progress(int(t), total, L);
      });
      continue;
    }
    GpuLoss loss(device, lp[0].width, lp[0].height, lp[0].thermal_width, lp[0].thermal_height, batch, cfg);
    std::vector<size_t> order(lp.size());
    for (int it = 0; it < st.iterations; ++it) {
      if (o.fixed_support && it > 0 && it % st.halve_every == 0) {
        build_level(estimate(), st.level, lp.size());
        loss.forget_uploads();  // the pairs changed in place, at the same addresses
      }
      // A batch without repeats: the first `batch` of a fresh partial shuffle.
      for (size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::vector<const LossPair*> b;
      for (int k = 0; k < batch; ++k) {
        std::uniform_int_distribution<size_t> pick(size_t(k), order.size() - 1);
        std::swap(order[size_t(k)], order[pick(rng)]);
        b.push_back(&lp[order[size_t(k)]]);
      }
      loss.set_batch(b);
      ParamVec g;
      const double L = loss.evaluate(scale_params(estimate(), s), &g);
      to_full_resolution(g, s);
      g = ax.gradient_to_search(g);
      ++t;
      const double lr_t = st.lr_scale * std::ldexp(1.0, -(it / st.halve_every));
      for (int k = 0; k < kNumParams; ++k) {
        const size_t K = size_t(k);
        m[K] = b1 * m[K] + (1 - b1) * g[K];
        v[K] = b2 * v[K] + (1 - b2) * g[K] * g[K];
        const double mh = m[K] / (1 - std::pow(b1, double(t))), vh = v[K] / (1 - std::pow(b2, double(t)));
        x[K] -= lr_t * base_lr[k] * mh / (std::sqrt(vh) + eps);
      }
      run.loss_curve.push_back(L);
      if (o.progress) o.progress(int(t), total, L);
    }
  }
  run.params = estimate();
  run.iterations = t;
  const size_t tail = std::min<size_t>(10, run.loss_curve.size());
  for (size_t i = run.loss_curve.size() - tail; i < run.loss_curve.size(); ++i) run.final_loss += run.loss_curve[i] / double(tail);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace heatnet::calib
