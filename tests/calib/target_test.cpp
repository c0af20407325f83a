// The target-based baseline: synth's circle board is detected where the rig projects it, and
// `heatnet calibrate-target` on a rendered board set recovers the true calibration; bad input
// stops with one line naming the file or key (exit 2, nothing written).
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "heatnet/calib/accuracy.hpp"
#include "heatnet/calib/target.hpp"
#include "heatnet/synth/synth.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/synth/board.hpp"
#include "io/temp_dir.hpp"
#include "support/run_command.hpp"

using namespace heatnet;
namespace fs = std::filesystem;

namespace {

std::vector<uint8_t> grey_of(const std::vector<uint8_t>& rgb) {
  std::vector<uint8_t> g(rgb.size() / 3);
  for (size_t i = 0; i < g.size(); ++i)
    g[i] = uint8_t(std::lround(0.299 * rgb[3 * i] + 0.587 * rgb[3 * i + 1] + 0.114 * rgb[3 * i + 2]));
  return g;
}

struct Errors {
  double worst = 0, sum = 0;
  int n = 0;
  void add(const std::vector<glm::dvec2>& a, const std::vector<glm::dvec2>& b) {
    for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i])), sum += glm::length(a[i] - b[i]), ++n;
  }
  double mean() const { return n ? sum / n : 1e9; }
};

struct BoardWorld {
  test::TempDir tmp{"target"};
  fs::path dir;
  BoardWorld() {
    synth::BoardSetOptions o;
    o.out = tmp.path / "board";
    o.preset = "small";
    o.seed = 2;
    o.boards = 16;
    o.threads = 2;
    synth::run_synth_board(o);
    dir = o.out;
  }
  fs::path copy(const std::string& name) const {
    const fs::path d = tmp.path / name;
    fs::copy(dir, d, fs::copy_options::recursive);
    return d;
  }
};

BoardWorld& world() {
  static BoardWorld w;
  return w;
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("synth board: detected circle centres lie on the analytic projections in RGB and thermal") {
  const synth::Rig rig = synth::make_rig(0.25, 1);  // the small preset's rig
  const synth::BoardSpec spec;
  const auto poses = synth::board_poses(rig, spec, 8, 11);
  const synth::BoardRenderer renderer(rig, spec, 4, 5);
  calib::CircleGrid grid;
  Errors rgb, ir, rgb_raw, ir_raw;
  int both = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const synth::BoardImages im = renderer.render(poses[i].cam_from_board, 100 + i);
    const auto truth_ir = synth::project_board(rig.thermal, rig.thermal_from_left, spec, poses[i].cam_from_board);
    std::vector<glm::dvec2> c, raw;
    const auto t8 = calib::thermal_to_8bit(im.thermal);
    REQUIRE(calib::find_circle_grid(t8, rig.thermal.width, rig.thermal.height, grid, c));
    REQUIRE(calib::find_circle_grid(t8, rig.thermal.width, rig.thermal.height, grid, raw, false));
    ir.add(c, truth_ir);
    ir_raw.add(raw, truth_ir);
    if (poses[i].view == synth::BoardView::ThermalOnly) continue;
    ++both;
    const auto g = grey_of(im.left);
    REQUIRE(calib::find_circle_grid(g, rig.left.width, rig.left.height, grid, c));
    REQUIRE(calib::find_circle_grid(g, rig.left.width, rig.left.height, grid, raw, false));
    const auto truth_left = synth::project_board(rig.left, synth::Pose{}, spec, poses[i].cam_from_board);
    rgb.add(c, truth_left);
    rgb_raw.add(raw, truth_left);
  }
  std::printf("board centres vs analytic projections, mean / worst: RGB %.3f / %.3f px (detector alone %.3f / %.3f), "
              "thermal %.3f / %.3f px (detector alone %.3f / %.3f)\n",
              rgb.mean(), rgb.worst, rgb_raw.mean(), rgb_raw.worst, ir.mean(), ir.worst, ir_raw.mean(), ir_raw.worst);
  CHECK(both == 6);
  // Circles 3-6 thermal pixels across: the mean is held to 0.1 px; single centres near the
  // thermal corners (strong distortion, noise) stray further.
  CHECK(rgb.mean() < 0.1);
  CHECK(ir.mean() < 0.1);
  CHECK(rgb.worst < 0.35);
  CHECK(ir.worst < 0.35);
}

TEST_CASE("calibrate-target on a rendered board set recovers the true calibration") {
  BoardWorld& w = world();
  const fs::path out = w.tmp.path / "res" / "target.json";
  auto r = test::run_command(std::string(HEATNET_CLI) + " calibrate-target --data " + w.dir.string() + " --rig " +
                             (w.dir / "rig.json").string() + " --out " + out.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(fs::exists(w.tmp.path / "res" / "target_camchain.yaml"));
  const calib::CalibResult c = calib::read_calib_json(out);
  const synth::Rig rig = synth::read_rig_json(w.dir / "calibration.json");
  const calib::Pose T = c.params.pose();
  const double rot_deg = glm::length(calib::log_so3(T.R * glm::transpose(rig.thermal_from_left.R))) * 180 / 3.14159265358979323846;
  const double trans_cm = glm::length(T.t - rig.thermal_from_left.t) * 100;
  std::printf("calibrate-target (small rig, 16 boards): rotation %.4f deg, translation %.3f cm, fx %.3f (true %.3f), "
              "cx %.3f (%.3f), cy %.3f (%.3f), k1 %.4f (%.4f)\n",
              rot_deg, trans_cm, c.params.fx, rig.thermal.fx, c.params.cx, rig.thermal.cx, c.params.cy, rig.thermal.cy,
              c.params.dist[0], rig.thermal.dist[0]);
  CHECK(rot_deg < 0.15);
  CHECK(trans_cm < 1.0);
  CHECK(std::abs(c.params.fx / rig.thermal.fx - 1) < 0.005);
  CHECK(std::abs(c.params.fy / rig.thermal.fy - 1) < 0.005);
  CHECK(std::hypot(c.params.cx - rig.thermal.cx, c.params.cy - rig.thermal.cy) < 1.0);
  CHECK(std::abs(c.params.dist[0] - rig.thermal.dist[0]) < 0.03);
  const auto j = nlohmann::json::parse(std::ifstream(out));
  CHECK(j.at("target").at("found_thermal").get<int>() == 16);
  CHECK(j.at("target").at("found_both").get<int>() == 12);
  CHECK(j.at("target").at("rms_thermal_px").get<double>() < 0.1);
}

TEST_CASE("calibrate-target: bad input stops with one line naming the file or key, exit 2, no output") {
  BoardWorld& w = world();
  auto expect = [&](const fs::path& data, const fs::path& rig, const std::string& names) {
    const fs::path out = w.tmp.path / "bad.json";
    auto r = test::run_command(std::string(HEATNET_CLI) + " calibrate-target --data " + data.string() + " --rig " + rig.string() +
                               " --out " + out.string());
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(lines(r.output) == 1);
    CHECK(r.output.find(names) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(w.tmp.path / "bad_camchain.yaml"));
  };
  {  // rig file missing a key
    nlohmann::json j = nlohmann::json::parse(std::ifstream(w.dir / "rig.json"));
    j.erase("K_rgb");
    const fs::path rig = w.tmp.path / "rig_no_K.json";
    std::ofstream(rig) << j.dump();
    expect(w.dir, rig, "K_rgb");
  }
  const fs::path rig = w.dir / "rig.json";
  {  // a thermal frame without its RGB partner
    const fs::path d = w.copy("unmatched");
    fs::remove(d / "fl_rgb" / "fl_rgb_board_003.png");
    expect(d, rig, "fl_ir_board_003.png");
  }
  {  // no board in any thermal image
    const fs::path d = w.copy("blank_ir");
    for (const auto& e : fs::directory_iterator(d / "fl_ir")) {
      io::Image im = io::Image::make(160, 128, 1, 16);
      std::fill(im.u16.begin(), im.u16.end(), uint16_t(23000));
      io::write_image(e.path(), im);
    }
    expect(d, rig, "fl_ir: no 4x11 circle grid");
  }
  {  // a thermal image of another size than the rig's
    const fs::path d = w.copy("small_ir");
    io::write_image(d / "fl_ir" / "fl_ir_board_005.png", io::Image::make(20, 10, 1, 16));
    expect(d, rig, "fl_ir_board_005.png");
  }
}

TEST_CASE("calib-compare: the truth scores zero, a principal point 2 px off scores 2 px, a missing file is one line") {
  test::TempDir tmp{"compare"};
  synth::SynthOptions o;
  o.out = tmp.path / "world";
  o.preset = "tiny";
  o.seed = 4;
  o.threads = 2;
  synth::run_synth(o);
  const synth::Rig rig = synth::read_rig_json(o.out / "calibration.json");
  calib::CalibResult c;
  c.params = calib::true_params(rig);
  calib::write_calib_json(tmp.path / "truth.json", c);
  c.params.cx += 2;
  calib::write_calib_json(tmp.path / "shifted.json", c);
  auto score = [&](const std::string& name) {
    auto r = test::run_command(std::string(HEATNET_CLI) + " calib-compare --calib " + (tmp.path / name).string() + " --truth " +
                               (o.out / "calibration.json").string() + " --data " + (o.out / "freiburg" / "train" / "seq_00_day").string());
    INFO(r.output);
    REQUIRE(r.status == 0);
    return nlohmann::json::parse(r.output);
  };
  const auto t = score("truth.json");
  CHECK(t.at("frames").get<int>() == 3);
  CHECK(t.at("reproj_px").get<double>() < 1e-6);
  CHECK(t.at("rot_deg").get<double>() < 1e-6);
  CHECK(t.at("pp_px").get<double>() < 1e-9);
  const auto s = score("shifted.json");
  CHECK(std::abs(s.at("reproj_px").get<double>() - 2) < 1e-3);
  CHECK(std::abs(s.at("pp_px").get<double>() - 2) < 1e-3);
  auto r = test::run_command(std::string(HEATNET_CLI) + " calib-compare --calib " + (tmp.path / "nothing.json").string() +
                             " --truth " + (o.out / "calibration.json").string() + " --data " + o.out.string());
  CHECK(r.status == 2);
  CHECK(lines(r.output) == 1);
  CHECK(r.output.find("nothing.json") != std::string::npos);
}
