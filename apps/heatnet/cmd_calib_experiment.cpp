// heatnet calib-experiment: the accuracy experiment of the target-less calibration on a
// synthetic drive with known calibration (issue 7's "must show"): start 3 degrees and 5 cm off
// in pose, 5% in focal length, 10 px in principal point, zero distortion; calibrate; report
// the mean reprojection distance (valid true-depth pixels, estimated vs true calibration) and
// the parameter errors, with timings.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>

#include "commands.hpp"
#include "heatnet/calib/accuracy.hpp"
#include "heatnet/calib/calibrator.hpp"
#include "heatnet/calib/drive.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/synth/rig.hpp"

namespace heatnet::cli {
namespace fs = std::filesystem;

namespace {

using Metrics = calib::AccuracyMetrics;

// The mean loss over all `pairs` (batches of up to 10) at pyramid level `level`, for each of
// `params` (full-resolution parameters): whether the objective prefers the truth to what the
// optimiser found, over the same images.
std::vector<double> full_loss(const std::vector<calib::LossPair>& pairs, const calib::LossConfig& base, int level,
                              const std::vector<calib::ThermalParams>& params) {
  const calib::Pinhole& K = base.K_rgb;
  std::vector<calib::LossPair> lp = pairs;
  const double fr = K.fx / params[0].fx;
  for (int l = 0; l < level; ++l)
    for (auto& p : lp) p = calib::downsample(p, fr);
  const double sc = std::ldexp(1.0, -level);
  calib::LossConfig cfg = base;
  cfg.K_rgb = calib::scale_pinhole(K, sc);
  const int nb = std::min<int>(10, int(lp.size()));
  calib::GpuLoss gl(gpu::Device::global(), lp[0].width, lp[0].height, lp[0].thermal_width, lp[0].thermal_height, nb, cfg);
  std::vector<double> out;
  for (const calib::ThermalParams& p : params) out.push_back(calib::loss_over_pairs(gl, lp, nb, calib::scale_params(p, sc)));
  return out;
}

// The double-precision loss along each of ten axes through the truth (pose about the thermal
// camera's own axes, focal lengths, principal point), in one edge scaling: where along each
// axis the objective is lowest. The parabola through the lowest sample and its neighbours
// places the minimum between samples.
void scan_axes(const std::vector<calib::LossPair>& pairs, const calib::Pinhole& K, const calib::ThermalParams& truth,
               calib::EdgeScale form, double sigma, int taps) {
  std::vector<const calib::LossPair*> ptrs;
  for (const auto& p : pairs) ptrs.push_back(&p);
  const double deg = 3.14159265358979323846 / 180;
  struct Axis {
    const char* name;
    double step;  // per sample
    const char* unit;
  };
  const Axis axes[] = {{"rot_x", 0.2, "deg"}, {"rot_y", 0.2, "deg"}, {"rot_z", 0.2, "deg"}, {"t_x", 1.0, "cm"},
                       {"t_y", 1.0, "cm"},    {"t_z", 2.0, "cm"},    {"fx", 0.5, "%"},     {"fy", 0.5, "%"},
                       {"cx", 1.0, "px"},     {"cy", 1.0, "px"}};
  const int R = 4;
  for (int a = 0; a < 10; ++a) {
    std::printf("%-6s", axes[a].name);
    {
      calib::LossConfig cfg;
      cfg.K_rgb = K;
      cfg.edge_scale = form;
      cfg.blur_sigma = sigma;
      cfg.blur_taps = taps;
      std::vector<double> L;
      for (int i = -R; i <= R; ++i) {
        const double d = i * axes[a].step;
        calib::ThermalParams q = truth;
        calib::Pose T = truth.pose();
        glm::dvec3 e(0.0);
        e[a % 3] = 1.0;
        if (a < 3) T.R = calib::exp_so3(e * (d * deg)) * T.R, T.t = calib::exp_so3(e * (d * deg)) * T.t;
        if (a >= 3 && a < 6) T.t += e * (d / 100);
        if (a < 6) q.xi = calib::log_se3(T);
        if (a == 6) q.fx *= 1 + d / 100;
        if (a == 7) q.fy *= 1 + d / 100;
        if (a == 8) q.cx += d;
        if (a == 9) q.cy += d;
        L.push_back(calib::loss_reference(ptrs, q, cfg));
      }
      const int m = int(std::min_element(L.begin(), L.end()) - L.begin());
      double off = m - R;
      if (m > 0 && m < 2 * R) {
        const double den = L[size_t(m) - 1] - 2 * L[size_t(m)] + L[size_t(m) + 1];
        if (den > 0) off += 0.5 * (L[size_t(m) - 1] - L[size_t(m) + 1]) / den;
      }
      std::printf("  %s min at %+7.3f %-3s (L truth %.5f, range %.5f)", form == calib::EdgeScale::Fixed ? "fixed" : form == calib::EdgeScale::Matched ? "matched" : "centred",
                  off * axes[a].step, axes[a].unit, L[size_t(R)], *std::max_element(L.begin(), L.end()) - L[size_t(m)]);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
}

// With HEATNET_PROFILE=1: GPU time per kernel (timestamps) on stderr.
void print_profile() {
  if (!std::getenv("HEATNET_PROFILE")) return;
  for (const auto& [name, t] : gpu::Device::global().stream().timings())
    std::fprintf(stderr, "  %-28s %8llu dispatches %10.1f ms\n", name.c_str(), (unsigned long long)t.count, t.total_ms);
}

}  // namespace

void add_calib_experiment_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calib-experiment", "Accuracy and speed of the target-less calibration on a synthetic drive");
  cmd->footer(
      "DIR: a synth drive (e.g. OUT/freiburg/train/seq_00_day/00 of heatnet synth); TRUTH: that world's\n"
      "calibration.json. The initial guess is the truth moved 3 degrees (random axis) and 5 cm (random\n"
      "direction) in pose, focal lengths 5% off, principal point 10 px off in x and y (random signs), zero\n"
      "distortion, all by --seed. Prints the five metrics: mean reprojection distance in thermal pixels\n"
      "(every second true-depth pixel of the drive's chosen frames), rotation (deg), translation (cm),\n"
      "focal (%), principal point (px), and each per axis (after_axes). Schedules as in heatnet calibrate\n"
      "--help (names or stage lists).");
  auto data = std::make_shared<std::vector<std::string>>();
  auto truth_path = std::make_shared<std::string>(),
       depth = std::make_shared<std::string>("stereo"), schedule = std::make_shared<std::string>("auto"),
       json_out = std::make_shared<std::string>();
  auto iterations = std::make_shared<int>(0), pairs = std::make_shared<int>(600), batch = std::make_shared<int>(10);
  auto seed = std::make_shared<uint64_t>(1);
  auto probe = std::make_shared<bool>(false);
  auto depth_stats = std::make_shared<bool>(false);
  cmd->add_flag("--depth-stats", *depth_stats, "Only compare the depth the loss gets with the true depth on the chosen frames");
  auto check = std::make_shared<bool>(false);
  cmd->add_flag("--check-truth", *check, "After calibrating, print the loss over all pairs at the truth, the start and the result, per level");
  auto init_error = std::make_shared<double>(1.0);
  cmd->add_option("--init-error", *init_error,
                  "Scale of the initial error (default 1; 0 starts at the truth: whether the objective holds it there)");
  auto sigma = std::make_shared<double>(3.0);
  auto taps = std::make_shared<int>(51);
  cmd->add_option("--blur-sigma", *sigma, "Sigma of the loss's Gaussian in RGB pixels (default 3, the paper's)");
  cmd->add_option("--blur-taps", *taps, "Taps of the loss's Gaussian (odd; default 51, the paper's)");
  auto scan = std::make_shared<bool>(false);
  cmd->add_flag("--scan", *scan, "Only print where the double-precision loss is lowest along ten axes through the truth");
  auto edge_scale = std::make_shared<std::string>("centred");
  cmd->add_option("--edge-scale", *edge_scale, "centred (default), matched or fixed (the paper's): how the thermal edges are scaled (calib/loss.hpp)")
      ->check(CLI::IsMember({"matched", "fixed", "centred"}));
  auto occlusion = std::make_shared<bool>(true);
  cmd->add_flag("--occlusion,!--no-occlusion", *occlusion,
                "Leave out the RGB pixels the thermal camera cannot see, re-found at every stage (default on)");
  auto fixed_support = std::make_shared<bool>(false);
  cmd->add_flag("--fixed-support", *fixed_support,
                "Sum the loss over the pixels landing inside the thermal image at each stage's start (renewed at every halving)");
  auto thermal_psf = std::make_shared<double>(calib::kDefaultThermalPsf);
  cmd->add_option("--thermal-psf", *thermal_psf,
                  "Blur of the thermal optics, a Gaussian sigma in thermal pixels, matched on the RGB (default 0: off; the "
                  "synthetic world's is 0.7)")
      ->check(CLI::Range(0.0, 10.0))
      ->type_name("SIGMA");
  auto axis = std::make_shared<bool>(false);
  cmd->add_flag("--axis-coordinates", *axis,
                "Optimise cx, cy as where the RGB optical axis lands (calib/axis_coordinates.hpp): the rotation-principal point valley becomes one coordinate");
  cmd->add_flag("--probe", *probe, "Only print the loss between the truth and the initial guess, per pyramid level");
  cmd->add_option("--data", *data, "Synthetic drive folders (or folders of drives)")->required()->type_name("DIR");
  cmd->add_option("--truth", *truth_path, "The world's calibration.json")->required()->type_name("TRUTH");
  cmd->add_option("--depth", *depth, "stereo (default) or files")->check(CLI::IsMember({"stereo", "files"}));
  cmd->add_option("--schedule", *schedule, "auto (default), paper, pyramid, pyramid-fine, pyramid-lbfgs, pyramid-newton, pyramid2, or a stage list (below)");
  cmd->add_option("--iterations", *iterations, "Total iterations (default: the schedule's)");
  cmd->add_option("--pairs", *pairs, "Pairs (default 600, or all the drive has)");
  cmd->add_option("--batch", *batch, "Batch (default 10)");
  cmd->add_option("--seed", *seed, "Seed of the initial error, pairs and batches (default 1)");
  cmd->add_option("--json", *json_out, "Also write the result as JSON here");
  auto bench = std::make_shared<std::vector<int>>();
  cmd->add_option("--time-only", *bench, "Only time loss + gradient for a batch of --batch images of W H (RGB = thermal size)")
      ->expected(2);
  cmd->callback([=] {
    if (!bench->empty()) {
      const int W = (*bench)[0], H = (*bench)[1];
      calib::LossConfig cfg;
      cfg.K_rgb = {0.8 * W, 0.8 * W, W / 2.0, H / 2.0};
      cfg.edge_scale = calib::parse_edge_scale(*edge_scale);
      // Two batches of distinct pairs, alternated, so every iteration uploads its images as a
      // calibration with random batches does.
      std::vector<calib::LossPair> bench_pairs;
      for (int k = 0; k < 2 * *batch; ++k) {
        std::vector<float> g(size_t(W) * H), d(size_t(W) * H, 8.0f), t(size_t(W) * H);
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) {
            g[size_t(y) * W + x] = float(0.5 + 0.3 * std::sin(0.1 * x + k) * std::cos(0.13 * y));
            t[size_t(y) * W + x] = float(22300 + 300 * std::sin(0.1 * x + k + 0.02) * std::cos(0.13 * y));
          }
        bench_pairs.push_back(calib::make_loss_pair(g, d, W, H, t, W, H, 1.0));
      }
      calib::GpuLoss gl(gpu::Device::global(), W, H, W, H, *batch, cfg);
      std::vector<const calib::LossPair*> b[2];
      for (size_t k = 0; k < bench_pairs.size(); ++k) b[k % 2].push_back(&bench_pairs[k]);
      calib::ThermalParams prm = calib::initial_guess(cfg.K_rgb.fx * 0.01, 0.01, W, H);
      calib::ParamVec grad;
      gl.set_batch(b[1]);
      gl.evaluate(prm, &grad);  // warm-up: pipelines, allocations
      const int reps = 4;
      const auto t0 = std::chrono::steady_clock::now();
      std::clock_t c0 = std::clock();
      for (int i = 0; i < reps; ++i) {
        gl.set_batch(b[i % 2]);
        gl.evaluate(prm, &grad);
      }
      const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
      // CPU time of the process (lavapipe's threads included): on this shared 2-core machine
      // the wall time depends on what else runs, the CPU time much less.
      const double cpu_ms = 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC / reps;
      std::printf("{\"size\": [%d, %d], \"batch\": %d, \"edge_scale\": \"%s\", \"ms_per_iteration\": %.1f, \"cpu_ms_per_iteration\": %.1f, "
                  "\"paper_schedule_s\": %.0f}\n",
                  W, H, *batch, edge_scale->c_str(), ms, cpu_ms, ms * 8000 / 1e3);
      print_profile();
      return;
    }
    const synth::Rig rig = synth::read_rig_json(*truth_path);
    const std::vector<calib::Stage> stages = calib::named_schedule(*schedule, rig.thermal.width, *iterations);  // before any loading
    calib::ThermalParams truth;
    truth.xi = calib::log_se3(rig.thermal_from_left);
    truth.fx = rig.thermal.fx;
    truth.fy = rig.thermal.fy;
    truth.cx = rig.thermal.cx;
    truth.cy = rig.thermal.cy;
    truth.dist = rig.thermal.dist;
    std::mt19937_64 g(*seed * 7919 + 17);
    std::normal_distribution<double> nd;
    auto unit = [&] {
      glm::dvec3 v(nd(g), nd(g), nd(g));
      return glm::normalize(v);
    };
    auto sign = [&] { return (g() & 1) ? 1.0 : -1.0; };
    const double deg = 3.14159265358979323846 / 180;
    calib::Pose T = truth.pose();
    const double ie = *init_error;
    T.R = calib::exp_so3(unit() * (3 * deg * ie)) * T.R;
    T.t += unit() * (0.05 * ie);
    calib::ThermalParams init;
    init.xi = calib::log_se3(T);
    init.fx = truth.fx * (1 + 0.05 * ie * sign());
    init.fy = init.fx * truth.fy / truth.fx;
    init.cx = truth.cx + 10 * ie * sign();
    init.cy = truth.cy + 10 * ie * sign();
    init.dist = ie == 0 ? truth.dist : std::array<double, 4>{0, 0, 0, 0};
    calib::RigFile rf;
    rf.K_rgb = {rig.left.fx, rig.left.fy, rig.left.cx, rig.left.cy};
    rf.baseline_m = rig.baseline();
    rf.thermal_width = rig.thermal.width;
    rf.thermal_height = rig.thermal.height;
    rf.initial = init;
    rf.thermal_psf_px = *thermal_psf;
    const calib::DepthSource ds = *depth == "files" ? calib::DepthSource::Files : calib::DepthSource::Stereo;
    const auto t_load = std::chrono::steady_clock::now();
    std::vector<std::string> keys;
    const std::vector<fs::path> dirs(data->begin(), data->end());
    const auto lp = calib::load_pairs(dirs, rf, ds, *pairs, *seed, &keys);
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
    // The metric uses the true depth of the same frames, whatever depth the calibration had.
    std::vector<calib::FrameData> eval;
    for (const fs::path& d : calib::find_drives(dirs))
      for (const auto& f : calib::list_drive(d, calib::DepthSource::Files))
        if (std::find(keys.begin(), keys.end(), (d / f.key).string()) != keys.end())
          eval.push_back(calib::load_frame(f, rf, calib::DepthSource::Files));
    calib::CalibOptions o;
    o.stages = stages;
    o.batch = *batch;
    o.seed = *seed;
    o.loss.K_rgb = rf.K_rgb;
    o.loss.edge_scale = calib::parse_edge_scale(*edge_scale);
    o.mask_occlusion = *occlusion;
    o.fixed_support = *fixed_support;
    o.axis_coordinates = *axis;
    o.loss.blur_sigma = *sigma;
    o.loss.blur_taps = *taps;
    o.progress = [](int it, int total, double loss) {
      if (it % std::max(1, total / 20) == 0 || it == total) std::fprintf(stderr, "  %d/%d loss %.6g\n", it, total, loss);
    };
    if (*scan) {
      scan_axes(lp, rf.K_rgb, truth, calib::parse_edge_scale(*edge_scale), *sigma, *taps);
      return;
    }
    if (*probe) {
      // The loss landscape along the line from the truth to the initial guess, per level.
      std::vector<calib::LossPair> level = lp;
      for (int l = 0; l < 3; ++l) {
        const double sc = std::ldexp(1.0, -l);
        calib::LossConfig cfg = o.loss;
        cfg.K_rgb = calib::scale_pinhole(rf.K_rgb, sc);
        const int nb = std::min<int>(10, int(level.size()));
        calib::GpuLoss gl(gpu::Device::global(), level[0].width, level[0].height, level[0].thermal_width,
                          level[0].thermal_height, nb, cfg);
        std::vector<const calib::LossPair*> b;
        for (int i = 0; i < nb; ++i) b.push_back(&level[size_t(i)]);
        gl.set_batch(b);
        std::fprintf(stderr, "level %d:", l);
        const auto vt = truth.to_vector(), vi = init.to_vector();
        for (double a : {0.0, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0}) {
          calib::ParamVec v;
          for (int k = 0; k < calib::kNumParams; ++k) v[size_t(k)] = vt[size_t(k)] + a * (vi[size_t(k)] - vt[size_t(k)]);
          std::fprintf(stderr, " %.2f:%.5f", a, gl.evaluate(calib::scale_params(calib::ThermalParams::from_vector(v), sc)));
        }
        std::fprintf(stderr, "\n");
        for (auto& p : level) p = calib::downsample(p, rf.K_rgb.fx / init.fx);
      }
      return;
    }
    if (*depth_stats) {
      // Coverage and errors of the depth the loss gets, against the truth; "parallax" is the
      // thermal-pixel error that a depth error makes through the rig's translation.
      if (eval.size() != lp.size()) throw UsageError("--depth-stats needs --pairs at least the drive's frame count");
      long long has_true = 0, has_est = 0, est_no_true = 0, bad10 = 0, par_n = 0, par_big = 0;
      double par_sum = 0, par_max = 0;
      const double tn = glm::length(truth.pose().t);
      for (size_t i = 0; i < lp.size(); ++i)
        for (size_t k = 0; k < lp[i].depth.size(); ++k) {
          const float de = lp[i].depth[k], dt = eval[i].depth[k];
          has_true += dt > 0;
          has_est += de > 0;
          if (de > 0 && !(dt > 0)) ++est_no_true;
          if (de > 0 && dt > 0) {
            if (std::abs(de / dt - 1) > 0.1) ++bad10;
            const double par = truth.fx * tn * std::abs(1.0 / de - 1.0 / dt);
            par_sum += par;
            par_max = std::max(par_max, par);
            par_big += par > 0.5;
            ++par_n;
          }
        }
      std::printf("{\"true_depth_px\": %lld, \"est_depth_px\": %lld, \"est_where_no_true\": %lld, \"rel_err_over_10pct\": %lld, "
                  "\"parallax_mean_px\": %.4f, \"parallax_max_px\": %.3f, \"parallax_over_half_px\": %lld}\n",
                  has_true, has_est, est_no_true, bad10, par_n ? par_sum / double(par_n) : 0.0, par_max, par_big);
      return;
    }
    const Metrics before = calib::calibration_accuracy(init, truth, rf.K_rgb, eval);
    const calib::CalibRun r = calib::calibrate(gpu::Device::global(), lp, init, o);
    const Metrics after = calib::calibration_accuracy(r.params, truth, rf.K_rgb, eval);
    print_profile();
    if (*check)
      for (int l = 0; l < 3; ++l) {
        const auto L = full_loss(lp, o.loss, l, {init, truth, r.params});
        std::fprintf(stderr, "level %d: loss over all pairs: start %.6f truth %.6f found %.6f\n", l, L[0], L[1], L[2]);
      }
    // One JSON object; sized first, since a stage list makes the schedule arbitrarily long.
    const auto format = [&](char* buf, size_t size) {
      return std::snprintf(
          buf, size,
          "{\"seed\": %llu, \"depth\": \"%s\", \"schedule\": \"%s\", \"edge_scale\": \"%s\", \"occlusion\": %s, \"fixed_support\": %s, \"thermal_psf\": %.2f, \"axis_coordinates\": %s, \"pairs\": %zu, "
          "\"rgb\": [%d, %d], \"thermal\": [%d, %d], "
          "\"iterations\": %lld, \"seconds\": %.2f, \"ms_per_iteration\": %.2f, \"load_seconds\": %.2f, "
          "\"before\": {\"reproj_px\": %.4f, \"rot_deg\": %.4f, \"trans_cm\": %.3f, \"focal_pct\": %.3f, \"pp_px\": %.3f}, "
          "\"after\": {\"reproj_px\": %.4f, \"rot_deg\": %.4f, \"trans_cm\": %.3f, \"focal_pct\": %.3f, \"pp_px\": %.3f}, "
          "\"xi\": [%.7f, %.7f, %.7f, %.7f, %.7f, %.7f], \"K\": [%.4f, %.4f, %.4f, %.4f], "
          "\"dist\": [%.5f, %.5f, %.6f, %.6f], \"dist_true\": [%.5f, %.5f, %.6f, %.6f], \"final_loss\": %.6g, "
          "\"after_axes\": {\"rot_deg\": [%.4f, %.4f, %.4f], \"trans_cm\": [%.3f, %.3f, %.3f], "
          "\"focal_pct\": [%.3f, %.3f], \"pp_px\": [%.3f, %.3f]}}",
          (unsigned long long)*seed, depth->c_str(), schedule->c_str(), edge_scale->c_str(),
          *occlusion ? "true" : "false", *fixed_support ? "true" : "false", *thermal_psf, *axis ? "true" : "false", lp.size(), lp[0].width, lp[0].height, lp[0].thermal_width,
          lp[0].thermal_height, r.iterations, r.seconds, 1e3 * r.seconds / double(std::max(1LL, r.iterations)), load_s,
          before.reproj_px, before.rot_deg, before.trans_cm, before.focal_pct, before.pp_px, after.reproj_px,
          after.rot_deg, after.trans_cm, after.focal_pct, after.pp_px, r.params.xi[0], r.params.xi[1], r.params.xi[2],
          r.params.xi[3], r.params.xi[4], r.params.xi[5], r.params.fx, r.params.fy, r.params.cx, r.params.cy, r.params.dist[0], r.params.dist[1],
          r.params.dist[2], r.params.dist[3], truth.dist[0], truth.dist[1], truth.dist[2], truth.dist[3], r.final_loss,
          after.rot_axes_deg.x, after.rot_axes_deg.y, after.rot_axes_deg.z, after.trans_axes_cm.x,
          after.trans_axes_cm.y, after.trans_axes_cm.z, after.focal_axes_pct.x, after.focal_axes_pct.y,
          after.pp_axes_px.x, after.pp_axes_px.y);
    };
    std::string text(size_t(std::max(0, format(nullptr, 0))) + 1, '\0');
    format(text.data(), text.size());
    text.pop_back();
    const char* line = text.c_str();
    std::printf("%s\n", line);
    if (!json_out->empty()) io::write_atomic(*json_out, std::string(line) + "\n");
  });
}

}  // namespace heatnet::cli
