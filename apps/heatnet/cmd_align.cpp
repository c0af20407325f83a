// heatnet align: warp every raw thermal frame of a drive into the left RGB frame with a
// calibration (the fl_ir_aligned product the segmentation pipeline reads).
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "heatnet/calib/drive.hpp"
#include "heatnet/calib/products.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/image.hpp"

namespace heatnet::cli {
namespace fs = std::filesystem;

void add_align_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("align", "Warp raw thermal frames into the left RGB frame with a calibration");
  cmd->footer(
      "Reads CALIB.json (from heatnet calibrate: K_thermal, dist_thermal, T_thermal_from_rgb, K_rgb, baseline_m)\n"
      "and the drive DIR (fl_rgb/, fl_ir/, and fr_rgb/ or depth/ / fl_depth/). Writes OUT/fl_ir_aligned/\n"
      "fl_ir_aligned_<key>.png (16-bit raw, RGB size, 0 where the thermal camera does not see; pixels\n"
      "without depth are taken as infinitely far).");
  auto calib_path = std::make_shared<std::string>(), data = std::make_shared<std::string>(),
       out = std::make_shared<std::string>(), depth = std::make_shared<std::string>("stereo");
  cmd->add_option("--calib", *calib_path, "Calibration")->required()->type_name("CALIB.json");
  cmd->add_option("--data", *data, "Drive folder")->required()->type_name("DIR");
  cmd->add_option("--out", *out, "Output folder")->required()->type_name("DIR");
  cmd->add_option("--depth", *depth, "stereo (default) or files")->check(CLI::IsMember({"stereo", "files"}));
  cmd->callback([=] {
    const calib::CalibResult c = calib::read_calib_json(*calib_path);
    if (!c.K_rgb) throw InputError(*calib_path + ": missing key \"K_rgb\"");
    if (!c.baseline_m) throw InputError(*calib_path + ": missing key \"baseline_m\"");
    const calib::DepthSource ds = *depth == "files" ? calib::DepthSource::Files : calib::DepthSource::Stereo;
    calib::RigFile rig;
    rig.K_rgb = *c.K_rgb;
    rig.baseline_m = *c.baseline_m;
    const auto frames = calib::list_drive(*data, ds);
    const fs::path dir = fs::path(*out) / "fl_ir_aligned";
    fs::create_directories(dir);
    for (const auto& f : frames) {
      const io::Image t = io::read_image(f.thermal, {1, 16});
      rig.thermal_width = t.width;
      rig.thermal_height = t.height;
      const calib::FrameData d = calib::load_frame(f, rig, ds, false);
      const auto a = calib::align_thermal(t.u16, t.width, t.height, d.depth, d.width, d.height, c.params, *c.K_rgb);
      io::Image im = io::Image::make(d.width, d.height, 1, 16);
      im.u16 = a;
      io::write_image(dir / ("fl_ir_aligned_" + f.key + ".png"), im);
    }
    std::printf("align: %zu frames -> %s\n", frames.size(), dir.string().c_str());
  });
}

}  // namespace heatnet::cli
