// heatnet calibrate: the target-less thermal calibration (paper section IV-A) of one drive.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "heatnet/calib/calibrator.hpp"
#include "heatnet/calib/drive.hpp"
#include "heatnet/calib/products.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"

namespace heatnet::cli {
namespace fs = std::filesystem;

namespace {

struct CalibrateArgs {
  std::string data, rig, out, depth = "stereo", schedule = "auto", edge_scale = "centred";
  bool occlusion = true, fixed_support = false, axis_coordinates = false;
  int iterations = 0, batch = 10, pairs = 600;
  double thermal_psf = -1;  // < 0: the rig file's (default 0, off)
  uint64_t seed = 1;
  bool small_angle = false, quiet = false;
};

void progress_bar(int it, int total, double loss) {
  if (it != total && it % std::max(1, total / 200) != 0) return;
  const int width = 30, done = total ? int(double(it) / total * width) : width;
  std::fprintf(stderr, "\rcalibrate [%.*s%*s] %d/%d loss %.5g", done, "##############################", width - done, "",
               it, total, loss);
  if (it == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void run(const CalibrateArgs& a) {
  const calib::DepthSource depth = a.depth == "files" ? calib::DepthSource::Files : calib::DepthSource::Stereo;
  calib::RigFile rig = calib::read_rig_file(a.rig);
  if (a.thermal_psf >= 0) rig.thermal_psf_px = a.thermal_psf;
  calib::ThermalParams init = rig.initial;
  if (a.small_angle) init.form = calib::ExpForm::SmallAngle;
  calib::CalibOptions o;
  o.stages = calib::named_schedule(a.schedule, rig.thermal_width, a.iterations);  // a bad schedule stops before the loading
  std::vector<std::string> keys;
  const std::vector<calib::LossPair> pairs = calib::load_pairs({a.data}, rig, depth, a.pairs, a.seed, &keys);
  o.batch = a.batch;
  o.seed = a.seed;
  o.loss.K_rgb = rig.K_rgb;
  o.loss.edge_scale = calib::parse_edge_scale(a.edge_scale);
  o.mask_occlusion = a.occlusion;
  o.fixed_support = a.fixed_support;
  o.axis_coordinates = a.axis_coordinates;
  if (!a.quiet) o.progress = progress_bar;
  calib::CalibRun r = calib::calibrate(gpu::Device::global(), pairs, init, o);
  calib::CalibResult res;
  res.params = r.params;  // CALIB.json stores the full exp(xi), a rigid transform, for either form
  res.K_rgb = rig.K_rgb;
  res.baseline_m = rig.baseline_m;
  res.final_loss = r.final_loss;
  res.iterations = r.iterations;
  const fs::path out(a.out);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  const fs::path stem = out.parent_path() / out.stem();
  calib::write_calib_json(out, res);
  calib::write_camchain(stem.string() + "_camchain.yaml", res.params, rig.K_rgb, pairs[0].width, pairs[0].height,
                        rig.thermal_width, rig.thermal_height);
  calib::write_loss_plot(stem.string() + "_loss.png", r.loss_curve);
  calib::write_edge_overlay(stem.string() + "_before.png", pairs[0], init, rig.K_rgb);
  calib::write_edge_overlay(stem.string() + "_after.png", pairs[0], r.params, rig.K_rgb);
  std::printf("calibrate: %zu pairs, %lld iterations (%s) in %.1f s (%.1f ms/iteration), final loss %.6g -> %s\n",
              pairs.size(), r.iterations, a.schedule.c_str(), r.seconds, 1e3 * r.seconds / double(std::max(1LL, r.iterations)),
              r.final_loss, out.string().c_str());
  std::printf("  fx %.3f fy %.3f cx %.3f cy %.3f  k1 %.5f k2 %.5f p1 %.6f p2 %.6f\n", r.params.fx, r.params.fy, r.params.cx,
              r.params.cy, r.params.dist[0], r.params.dist[1], r.params.dist[2], r.params.dist[3]);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "Target-less thermal calibration from driving images (paper section IV-A)");
  cmd->footer(
      "DIR: a Freiburg-layout drive: fl_rgb/, fl_ir/ (raw 16-bit) and fr_rgb/ (--depth stereo) or depth/ or\n"
      "fl_depth/ (float32 metres .npy, --depth files), matched by file stem. RIG.json: K_rgb (3x3), baseline_m,\n"
      "width, height (thermal) and focal_mm + pixel_pitch_mm or K_thermal (the initial guess); optional\n"
      "thermal_psf_px (the thermal optics' blur in thermal pixels, matched on the RGB; default 0, off).\n"
      "Writes CALIB.json (K_thermal, dist_thermal, T_thermal_from_rgb, K_rgb, baseline_m, final_loss, iterations)\n"
      "and beside it <stem>_camchain.yaml, <stem>_loss.png, <stem>_before.png, <stem>_after.png.\n"
      "Schedules: auto (the default: coarse to fine, as deep as the thermal image is wide; at 640 wide: Adam on\n"
      "1/16, 1/8 and 1/4 resolution, 1750 iterations, then Newton-scaled L-BFGS on 1/4, 1/2 and full resolution\n"
      "with blurs of sigma 0.5-1, on at most 160 pairs; at 160 wide it is pyramid-newton), paper (the paper's: 8000\n"
      "iterations at full resolution with the sigma-3 blur, step halved every 500; on the synthetic rig its loss\n"
      "has its minimum 0.4-0.5 px from the truth at 640x512, so it cannot end closer), pyramid (1/4, 1/2, 1/1\n"
      "resolution, 1250 iterations), pyramid-fine (pyramid, then 1000 at full resolution with a sigma-1 blur),\n"
      "pyramid-lbfgs (pyramid, 500 at sigma 1, then 40 L-BFGS steps on all pairs at sigma 0.5), pyramid-newton\n"
      "(the same, its L-BFGS in variables scaled by the Hessian measured first), pyramid2 (1/2, 1/1, 900\n"
      "iterations), or a stage list: comma-separated L:ITERS:HALVE:LR[:SIGMA:TAPS] (Adam at pyramid level L,\n"
      "step halved every HALVE, from LR times the base step), lbfgs:L:STEPS[:SIGMA:TAPS] (L-BFGS on all pairs)\n"
      "or newton:L:STEPS[:SIGMA:TAPS] (the same in variables scaled by the Hessian measured first); --iterations\n"
      "rescales any. The paper's own set-up: --schedule paper --edge-scale fixed --no-occlusion.");
  auto a = std::make_shared<CalibrateArgs>();
  cmd->add_option("--data", a->data, "Drive folder (or a folder of drives: all of them)")->required()->type_name("DIR");
  cmd->add_option("--rig", a->rig, "Rig file (JSON)")->required()->type_name("RIG.json");
  cmd->add_option("--out", a->out, "Calibration output (JSON)")->required()->type_name("CALIB.json");
  cmd->add_option("--depth", a->depth, "stereo (OpenCV SGBM on fl_rgb/fr_rgb, default) or files")
      ->check(CLI::IsMember({"stereo", "files"}));
  cmd->add_option("--schedule", a->schedule, "auto (default), paper, pyramid, pyramid-fine, pyramid-lbfgs, pyramid-newton, pyramid2, or a stage list (below)");
  cmd->add_option("--edge-scale", a->edge_scale, "centred (default), matched or fixed (the paper's): how the thermal edges are scaled (calib/loss.hpp)")
      ->check(CLI::IsMember({"fixed", "matched", "centred"}));
  cmd->add_flag("--occlusion,!--no-occlusion", a->occlusion,
                "Leave out the RGB pixels the thermal camera cannot see, re-found at every stage (default on)");
  cmd->add_option("--thermal-psf", a->thermal_psf,
                  "Blur of the thermal optics, a Gaussian sigma in thermal pixels: the RGB is blurred to match before its edges are "
                  "taken (default: the rig file's thermal_psf_px, else 0: off)")
      ->check(CLI::Range(0.0, 10.0))
      ->type_name("SIGMA");
  cmd->add_flag("--fixed-support", a->fixed_support,
                "Sum the loss over the pixels landing inside the thermal image at each stage's start (renewed at every halving)");
  cmd->add_flag("--axis-coordinates", a->axis_coordinates,
                "Optimise cx, cy as where the RGB optical axis lands: the rotation-principal point valley becomes one coordinate");
  cmd->add_option("--iterations", a->iterations, "Total iterations (default: the schedule's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--batch", a->batch, "Pairs per iteration (default 10)")->check(CLI::PositiveNumber);
  cmd->add_option("--pairs", a->pairs, "Random pairs drawn from the drive (default 600)")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", a->seed, "Seed of the pair choice and batches (default 1)");
  cmd->add_flag("--small-angle", a->small_angle, "Use the paper's small-angle exponential (R = I + phi^) while optimising");
  cmd->add_flag("--quiet", a->quiet, "No progress bar");
  cmd->callback([a] { run(*a); });
}

}  // namespace heatnet::cli
