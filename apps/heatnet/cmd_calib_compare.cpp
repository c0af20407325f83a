// heatnet calib-compare: the five accuracy numbers of a CALIB.json against a synthetic world's
// true calibration, on that world's drives with their true depth.
#include <algorithm>
#include <cstdio>

#include "commands.hpp"
#include "heatnet/calib/accuracy.hpp"
#include "heatnet/calib/drive.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/synth/rig.hpp"

namespace heatnet::cli {
namespace fs = std::filesystem;

void add_calib_compare_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calib-compare", "Accuracy of a CALIB.json against a synthetic world's true calibration");
  cmd->footer(
      "DIR: synth drives with fl_depth/ (e.g. WORLD/freiburg/train/seq_00_day; all drives under it), TRUTH: the\n"
      "world's calibration.json. Prints one JSON line: mean reprojection distance in thermal pixels (every second\n"
      "true-depth pixel of every frame, estimated vs true calibration), rotation (deg), translation (cm), focal\n"
      "(%), principal point (px), the same numbers heatnet calib-experiment reports.");
  auto data = std::make_shared<std::vector<std::string>>();
  auto calib_path = std::make_shared<std::string>(), truth_path = std::make_shared<std::string>(),
       json_out = std::make_shared<std::string>(), depth_calib = std::make_shared<std::string>();
  auto max_frames = std::make_shared<int>(0);
  cmd->add_option("--calib", *calib_path, "The calibration to judge")->required()->type_name("CALIB.json");
  cmd->add_option("--truth", *truth_path, "The world's calibration.json")->required()->type_name("TRUTH");
  cmd->add_option("--data", *data, "Synthetic drive folders (or folders of drives)")->required()->type_name("DIR");
  cmd->add_option("--frames", *max_frames, "Use only the first N frames of each drive (default all)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--json", *json_out, "Also write the line here");
  cmd->add_option("--depth-calib", *depth_calib,
                  "calibration.json of the world --data comes from, when it is the same world at another preset's\n"
                  "resolution (presets share the geometry): its left camera back-projects the true depth")
      ->type_name("CALIB");
  cmd->callback([=] {
    const calib::CalibResult est = calib::read_calib_json(*calib_path);
    const synth::Rig rig = synth::read_rig_json(*truth_path);
    calib::RigFile rf;
    rf.K_rgb = {rig.left.fx, rig.left.fy, rig.left.cx, rig.left.cy};
    rf.baseline_m = rig.baseline();
    rf.thermal_width = rig.thermal.width;
    rf.thermal_height = rig.thermal.height;
    // The 3-D points: true depth through the left camera of the frames' own rig.
    calib::RigFile depth_rf = rf;
    if (!depth_calib->empty()) {
      const synth::Rig dr = synth::read_rig_json(*depth_calib);
      depth_rf.K_rgb = {dr.left.fx, dr.left.fy, dr.left.cx, dr.left.cy};
    }
    std::vector<calib::FrameData> frames;
    const std::vector<fs::path> dirs(data->begin(), data->end());
    for (const fs::path& d : calib::find_drives(dirs)) {
      int n = 0;
      for (const auto& f : calib::list_drive(d, calib::DepthSource::Files)) {
        if (*max_frames > 0 && n++ >= *max_frames) break;
        calib::FrameData fd = calib::load_frame(f, depth_rf, calib::DepthSource::Files, false);
        fd.thermal_width = rig.thermal.width;  // "inside" is judged in the judged camera's image
        fd.thermal_height = rig.thermal.height;
        frames.push_back(std::move(fd));
      }
    }
    const calib::AccuracyMetrics m = calib::calibration_accuracy(est.params, calib::true_params(rig), depth_rf.K_rgb, frames);
    char line[512];
    std::snprintf(line, sizeof line,
                  "{\"calib\": \"%s\", \"frames\": %zu, \"reproj_px\": %.4f, \"rot_deg\": %.4f, \"trans_cm\": %.3f, "
                  "\"focal_pct\": %.3f, \"pp_px\": %.3f, \"dist\": [%.5f, %.5f, %.6f, %.6f], \"dist_true\": [%.5f, %.5f, %.6f, %.6f]}",
                  calib_path->c_str(), frames.size(), m.reproj_px, m.rot_deg, m.trans_cm, m.focal_pct, m.pp_px, est.params.dist[0],
                  est.params.dist[1], est.params.dist[2], est.params.dist[3], rig.thermal.dist[0], rig.thermal.dist[1],
                  rig.thermal.dist[2], rig.thermal.dist[3]);
    std::printf("%s\n", line);
    if (!json_out->empty()) io::write_atomic(*json_out, std::string(line) + "\n");
  });
}

}  // namespace heatnet::cli
