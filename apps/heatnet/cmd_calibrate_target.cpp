// heatnet calibrate-target: the target-based baseline (circle board, OpenCV) of issue 7.
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "heatnet/calib/drive.hpp"
#include "heatnet/calib/products.hpp"
#include "heatnet/calib/target.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/synth/board.hpp"

namespace heatnet::cli {
namespace fs = std::filesystem;

void add_calibrate_target_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate-target", "Target-based thermal calibration from circle-board images (the baseline)");
  cmd->footer(
      "BOARD_DIR: fl_rgb/ (rectified left RGB) and fl_ir/ (raw 16-bit thermal) matched by file stem, showing an\n"
      "OpenCV asymmetric circle grid (dark circles in RGB, warm in thermal; heatnet synth-board writes one).\n"
      "cv::findCirclesGrid in both cameras (thermal scaled to 8 bit over its 1-99.5 percentile range and\n"
      "inverted), centres refined to the circles' grey-level centroids; cv::calibrateCamera on every thermal\n"
      "detection (k1 k2 p1 p2, k3 = 0, starting from RIG.json's guess); cv::stereoCalibrate on the frames found\n"
      "in both with K_rgb (no distortion) and the thermal intrinsics fixed -> T_thermal_from_rgb; then twice: the\n"
      "centres corrected for where a circle's centroid lands off its centre's image (perspective, distortion)\n"
      "under the estimate, and both calibrations rerun.\n"
      "Writes CALIB.json (as heatnet calibrate, plus \"target\": boards found per camera, RMS reprojection) and\n"
      "<stem>_camchain.yaml.");
  auto data = std::make_shared<std::string>(), rig = std::make_shared<std::string>(), out = std::make_shared<std::string>(),
       grid = std::make_shared<std::string>("4x11");
  auto spacing = std::make_shared<double>(0.1), diameter = std::make_shared<double>(0);
  cmd->add_option("--data", *data, "Board image folder")->required()->type_name("BOARD_DIR");
  cmd->add_option("--rig", *rig, "Rig file (JSON, as heatnet calibrate)")->required()->type_name("RIG.json");
  cmd->add_option("--out", *out, "Calibration output (JSON)")->required()->type_name("CALIB.json");
  cmd->add_option("--grid", *grid, "Circles COLSxROWS (default 4x11)");
  cmd->add_option("--spacing", *spacing, "Grid spacing s in metres: circles 2 s apart in a row, rows s apart (default 0.1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--diameter", *diameter, "Circle diameter in metres (default 0.8 x spacing, synth-board's)")->check(CLI::PositiveNumber);
  cmd->callback([=] {
    calib::CircleGrid g;
    synth::parse_grid(*grid, g.cols, g.rows);
    g.spacing = *spacing;
    g.diameter = *diameter;
    const calib::RigFile rf = calib::read_rig_file(*rig);
    const calib::TargetRun r = calib::calibrate_target(*data, rf, g);
    const fs::path o(*out);
    if (o.has_parent_path()) fs::create_directories(o.parent_path());
    io::write_atomic(o, calib::target_calib_json(r, g));
    calib::write_camchain((o.parent_path() / o.stem()).string() + "_camchain.yaml", r.calib.params, rf.K_rgb, r.width, r.height,
                          rf.thermal_width, rf.thermal_height);
    const calib::ThermalParams& p = r.calib.params;
    std::printf("calibrate-target: %d images, grid found in %d RGB, %d thermal, %d both; RMS thermal %.3f px, stereo %.3f px -> %s\n",
                r.images, r.found_rgb, r.found_thermal, r.found_both, r.rms_thermal_px, r.rms_stereo_px, o.string().c_str());
    std::printf("  fx %.3f fy %.3f cx %.3f cy %.3f  k1 %.5f k2 %.5f p1 %.6f p2 %.6f\n", p.fx, p.fy, p.cx, p.cy, p.dist[0],
                p.dist[1], p.dist[2], p.dist[3]);
  });
}

}  // namespace heatnet::cli
