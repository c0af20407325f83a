// heatnet calibrate / align on a tiny synthetic drive: the outputs and their formats, a few
// iterations with depth files and with stereo depth, and one-line errors (exit 2) naming the
// file or key for bad input.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "heatnet/calib/calibrator.hpp"
#include "heatnet/calib/camera_model.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"
#include "heatnet/synth/rig.hpp"
#include "heatnet/synth/synth.hpp"
#include "io/temp_dir.hpp"
#include "support/run_command.hpp"

using namespace heatnet;
namespace fs = std::filesystem;

namespace {

struct World {
  test::TempDir tmp{"calibcli"};
  fs::path drive, rig;
  double thermal_fx = 0;
  World() {
    synth::SynthOptions o;
    o.out = tmp.path / "synth";
    o.preset = "tiny";
    o.seed = 3;
    o.threads = 2;
    synth::run_synth(o);
    drive = o.out / "freiburg" / "train" / "seq_00_day" / "00";
    const synth::Rig r = synth::read_rig_json(o.out / "calibration.json");
    thermal_fx = r.thermal.fx;
    nlohmann::json j = {{"K_rgb", {{r.left.fx, 0, r.left.cx}, {0, r.left.fy, r.left.cy}, {0, 0, 1}}},
                        {"baseline_m", r.baseline()},
                        {"width", r.thermal.width},
                        {"height", r.thermal.height},
                        {"focal_mm", r.thermal.fx * 0.017},
                        {"pixel_pitch_mm", 0.017}};
    rig = tmp.path / "rig.json";
    std::ofstream(rig) << j.dump(2);
  }
  // A copy of the drive to break.
  fs::path copy(const std::string& name) const {
    fs::path d = tmp.path / name;
    fs::copy(drive, d, fs::copy_options::recursive);
    return d;
  }
};

World& world() {
  static World w;
  return w;
}

std::string cli() { return HEATNET_CLI; }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST_CASE("calibrate: a few iterations with depth files write CALIB.json, camchain, pictures, and align warps every frame") {
  World& w = world();
  const fs::path out = w.tmp.path / "res" / "calib.json";
  auto r = test::run_command(cli() + " calibrate --data " + w.drive.string() + " --rig " + w.rig.string() + " --out " +
                             out.string() + " --depth files --schedule paper --iterations 4 --batch 2 --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  const calib::CalibResult c = calib::read_calib_json(out);
  CHECK(c.iterations.value_or(0) == 4);
  CHECK(c.final_loss.has_value());
  REQUIRE(c.K_rgb.has_value());
  CHECK(std::abs(c.params.fx - w.thermal_fx) < 0.2 * c.params.fx);
  for (const char* suffix : {"_camchain.yaml", "_loss.png", "_before.png", "_after.png"})
    CHECK(fs::exists(out.parent_path() / (std::string("calib") + suffix)));
  const io::Image before = io::read_image(out.parent_path() / "calib_before.png");
  CHECK(before.channels == 3);

  const fs::path aligned = w.tmp.path / "aligned";
  r = test::run_command(cli() + " align --calib " + out.string() + " --data " + w.drive.string() + " --out " +
                        aligned.string() + " --depth files");
  INFO(r.output);
  REQUIRE(r.status == 0);
  int n = 0;
  for (const auto& e : fs::directory_iterator(aligned / "fl_ir_aligned")) {
    const io::Image im = io::read_image(e.path(), {1, 16});
    const io::Image rgb = io::read_image(w.drive / "fl_rgb" / ("fl_rgb_" + e.path().stem().string().substr(14) + ".png"));
    CHECK(im.width == rgb.width);
    CHECK(im.height == rgb.height);
    size_t covered = 0;
    for (uint16_t v : im.u16) covered += v > 0;
    CHECK(covered > im.u16.size() / 4);
    ++n;
  }
  CHECK(n == 3);
}

TEST_CASE("calibrate: stereo depth from fl_rgb and fr_rgb") {
  World& w = world();
  const fs::path out = w.tmp.path / "stereo.json";
  auto r = test::run_command(cli() + " calibrate --data " + w.drive.string() + " --rig " + w.rig.string() + " --out " +
                             out.string() + " --schedule paper --iterations 2 --batch 1 --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(calib::read_calib_json(out).iterations.value_or(0) == 2);
}

TEST_CASE("calibrate: bad input stops with one line naming the file or key, exit 2, no output") {
  World& w = world();
  auto expect = [&](const fs::path& data, const fs::path& rig, const std::string& depth, const std::string& names) {
    const fs::path out = w.tmp.path / "bad.json";
    auto r = test::run_command(cli() + " calibrate --data " + data.string() + " --rig " + rig.string() + " --out " +
                               out.string() + " --depth " + depth + " --iterations 1 --batch 1 --quiet");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(lines(r.output) == 1);
    CHECK(r.output.find(names) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  };
  {  // rig file missing a key
    nlohmann::json j = nlohmann::json::parse(std::ifstream(w.rig));
    j.erase("baseline_m");
    const fs::path rig = w.tmp.path / "rig_no_baseline.json";
    std::ofstream(rig) << j.dump();
    expect(w.drive, rig, "files", "baseline_m");
  }
  {  // a thermal blur out of range
    nlohmann::json j = nlohmann::json::parse(std::ifstream(w.rig));
    j["thermal_psf_px"] = -0.5;
    const fs::path rig = w.tmp.path / "rig_bad_psf.json";
    std::ofstream(rig) << j.dump();
    expect(w.drive, rig, "files", "thermal_psf_px");
  }
  fs::path first_ir;
  for (const auto& e : fs::directory_iterator(w.drive / "fl_ir")) first_ir = e.path();
  const std::string key = first_ir.stem().string().substr(6);
  {  // no matching thermal frame
    fs::path d = w.copy("no_ir");
    fs::remove(d / "fl_ir" / first_ir.filename());
    expect(d, w.rig, "files", "fl_rgb_" + key + ".png");
  }
  {  // thermal image of the wrong size
    fs::path d = w.copy("bad_ir");
    io::Image im = io::Image::make(20, 10, 1, 16);
    io::write_image(d / "fl_ir" / first_ir.filename(), im);
    expect(d, w.rig, "files", first_ir.filename().string());
  }
  {  // empty depth
    fs::path d = w.copy("no_depth");
    const io::Image rgb = io::read_image(d / "fl_rgb" / ("fl_rgb_" + key + ".png"));
    std::vector<float> zeros(size_t(rgb.width) * rgb.height, 0.0f);
    const fs::path dep = d / "fl_depth" / ("fl_depth_" + key + ".npy");
    io::write_npy(dep, {rgb.height, rgb.width}, zeros.data());
    expect(d, w.rig, "files", dep.filename().string());
  }
}

TEST_CASE("calibrate: a stage-list schedule (Adam, then L-BFGS) with occlusion masking, and a bad list stopping in one line") {
  World& w = world();
  const fs::path out = w.tmp.path / "stages.json";
  auto r = test::run_command(cli() + " calibrate --data " + w.drive.string() + " --rig " + w.rig.string() + " --out " +
                             out.string() + " --depth files --schedule 1:3:2:1,lbfgs:0:2:1:7 --occlusion --batch 2 --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(calib::read_calib_json(out).iterations.value_or(0) == 5);
  const fs::path bad = w.tmp.path / "bad_stages.json";
  r = test::run_command(cli() + " calibrate --data " + w.drive.string() + " --rig " + w.rig.string() + " --out " +
                        bad.string() + " --depth files --schedule 1:3:2,lbfgs:0:2 --quiet");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(lines(r.output) == 1);
  CHECK(r.output.find("'1:3:2'") != std::string::npos);
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("calibrate: the default schedule is auto, sized to the rig's thermal width") {
  World& w = world();
  const fs::path out = w.tmp.path / "auto.json";
  auto r = test::run_command(cli() + " calibrate --data " + w.drive.string() + " --rig " + w.rig.string() + " --out " +
                             out.string() + " --depth files --iterations 12 --batch 2 --quiet");
  INFO(r.output);
  REQUIRE(r.status == 0);
  int expected = 0;
  for (const calib::Stage& st : calib::named_schedule("auto", synth::read_rig_json(w.tmp.path / "synth" / "calibration.json").thermal.width, 12))
    expected += st.iterations;
  CHECK(calib::read_calib_json(out).iterations.value_or(0) == expected);
  CHECK(r.output.find("(auto)") != std::string::npos);
}
