#include <catch2/catch.hpp>
#include <cmath>
#include <algorithm>
#include <fstream>
#include <set>

#include "heatnet/data/classes.hpp"
#include "heatnet/data/freiburg.hpp"
#include "heatnet/data/mf.hpp"
#include "heatnet/data/rgb_sets.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"
#include "heatnet/synth/rig.hpp"
#include "heatnet/synth/synth.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;
namespace fs = std::filesystem;

namespace {
synth::SynthStats render_tiny(const fs::path& out, uint64_t seed, int threads = 2) {
  synth::SynthOptions o;
  o.out = out;
  o.preset = "tiny";
  o.seed = seed;
  o.threads = threads;
  return synth::run_synth(o);
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}
std::vector<fs::path> files_under(const fs::path& root) {
  std::vector<fs::path> v;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) v.push_back(fs::relative(e.path(), root));
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

TEST_CASE("synth tiny is deterministic for a seed, whatever the thread count") {
  test::TempDir a("synA"), b("synB"), c("synC");
  auto sa = render_tiny(a.path, 7, 2);
  render_tiny(b.path, 7, 1);
  render_tiny(c.path, 8, 2);
  CHECK(sa.seconds < 20);
  auto fa = files_under(a.path), fb = files_under(b.path);
  REQUIRE(fa == fb);
  CHECK(fa.size() > 60);
  int differing = 0;
  for (const auto& f : fa) {
    INFO(f);
    if (f == "synth.json") continue;
    CHECK(slurp(a.path / f) == slurp(b.path / f));
  }
  // Another seed: other images (names include per-drive stamps, so compare by position).
  auto fc = files_under(c.path);
  REQUIRE(fc.size() == fa.size());
  for (size_t i = 0; i < fa.size(); ++i)
    if (fa[i].extension() == ".png" && slurp(a.path / fa[i]) != slurp(c.path / fc[i])) ++differing;
  CHECK(differing > 40);
}

TEST_CASE("synth tiny shows every class, with label ids in range") {
  test::TempDir t("syncls");
  render_tiny(t.path, 1);
  std::set<int> seen;
  auto train = data::list_freiburg_train(t.path / "freiburg" / "train", t.path / "freiburg_gt" / "train");
  REQUIRE(train.size() == 6);
  for (const auto& s : train) {
    REQUIRE_FALSE(s.label.empty());
    auto f = data::load_freiburg(s);
    int top = 0;
    for (auto v : f.label) seen.insert(v), top = std::max<int>(top, v);
    CHECK(top < data::kNumClasses);  // ground truth has no ignore pixels in train
  }
  for (const char* cond : {"day", "night"})
    for (const auto& s : data::list_freiburg_test(t.path / "freiburg" / "test", cond)) {
      auto f = data::load_freiburg(s);  // checks 0..13
      for (auto v : f.label) seen.insert(v);
    }
  for (int c = 0; c < data::kNumClasses; ++c) {
    INFO("class " << c << " " << data::fr13_classes()[c].name);
    CHECK(seen.count(c));
  }
  std::set<int> vistas;
  for (const auto& e : fs::directory_iterator(t.path / "vistas" / "training" / "v1.2" / "labels")) {
    auto lab = io::read_label_png(e.path());
    for (auto v : lab.u8) vistas.insert(v);
    CHECK(*vistas.rbegin() < data::kVistasClasses);
  }
  CHECK(vistas.size() >= 15);  // many fine Vistas ids, not just one per 13-class id
}

TEST_CASE("fl_ir_aligned is the raw thermal re-warped with the true calibration and depth") {
  test::TempDir t("synwarp");
  render_tiny(t.path, 3);
  auto rig = synth::read_rig_json(t.path / "calibration.json");
  auto ref = synth::make_rig(0.125, 3);
  CHECK(rig.thermal.width == 80);
  CHECK(rig.thermal.height == 64);
  CHECK(rig.left.width == 240);
  CHECK(rig.thermal_from_left.t.x == Approx(ref.thermal_from_left.t.x));
  CHECK(rig.thermal.dist[0] == Approx(-0.4330));
  CHECK(rig.baseline() == Approx(0.5));

  // An independent re-warp: OpenCV's radtan model written out here, bilinear sampling.
  auto drive = t.path / "freiburg" / "train" / "seq_00_day" / "00";
  int checked = 0, covered = 0;
  for (const auto& e : fs::directory_iterator(drive / "fl_rgb")) {
    std::string ts = e.path().filename().string().substr(7);
    ts = ts.substr(0, ts.size() - 4);
    auto raw = io::read_image(drive / "fl_ir" / ("fl_ir_" + ts + ".png"), {1, 16, 80, 64});
    auto aligned = io::read_image(drive / "fl_ir_aligned" / ("fl_ir_aligned_" + ts + ".png"), {1, 16, 240, 81});
    auto depth = io::npy_as<float>(io::read_npy(drive / "fl_depth" / ("fl_depth_" + ts + ".npy")), "depth");
    REQUIRE(depth.size() == 240u * 81u);
    const auto& L = rig.left;
    const auto& T = rig.thermal;
    const auto& P = rig.thermal_from_left;
    for (int y = 0; y < 81; y += 3)
      for (int x = 0; x < 240; x += 7) {
        double d = depth[size_t(y) * 240 + x];
        double X[3] = {(x - L.cx) / L.fx, (y - L.cy) / L.fy, 1.0};
        double w = d > 0 ? d : 1.0, Y[3];
        for (int r = 0; r < 3; ++r) Y[r] = P.R[0][r] * X[0] * w + P.R[1][r] * X[1] * w + P.R[2][r] * X[2] * w + (d > 0 ? P.t[r] : 0);
        uint16_t got = aligned.at16(x, y);
        ++checked;
        if (Y[2] <= 0) continue;
        double a = Y[0] / Y[2], b = Y[1] / Y[2], r2 = a * a + b * b;
        double rad = 1 + T.dist[0] * r2 + T.dist[1] * r2 * r2;
        double u = T.fx * (a * rad + 2 * T.dist[2] * a * b + T.dist[3] * (r2 + 2 * a * a)) + T.cx;
        double v = T.fy * (b * rad + T.dist[2] * (r2 + 2 * b * b) + 2 * T.dist[3] * a * b) + T.cy;
        if (u < 0 || v < 0 || u > 79 || v > 63) {
          CHECK(got == 0);
          continue;
        }
        int x0 = std::min(int(u), 78), y0 = std::min(int(v), 62);
        double fx = u - x0, fy = v - y0;
        double want = (1 - fy) * ((1 - fx) * raw.at16(x0, y0) + fx * raw.at16(x0 + 1, y0)) +
                      fy * ((1 - fx) * raw.at16(x0, y0 + 1) + fx * raw.at16(x0 + 1, y0 + 1));
        INFO("pixel " << x << "," << y << " depth " << d);
        CHECK(std::abs(got - want) <= 1.0);
        ++covered;
      }
  }
  CHECK(checked > 1000);
  CHECK(covered > checked / 3);
}

TEST_CASE("readers read back what synth wrote: Freiburg test, MF, calibration files") {
  test::TempDir t("synread");
  auto stats = render_tiny(t.path, 5);
  CHECK(stats.train_day == 3);
  CHECK(stats.train_night == 3);
  auto day = data::list_freiburg_test(t.path / "freiburg" / "test", "day");
  auto night = data::list_freiburg_test(t.path / "freiburg" / "test", "night");
  CHECK(day.size() == 2);
  CHECK(night.size() == 2);
  CHECK(night[0].night);
  auto f = data::load_freiburg(night[0]);
  CHECK(f.thermal.width == 240);
  // Thermal counts sit in the authors' clip range wherever there is coverage.
  size_t inside = 0, nonzero = 0;
  for (auto v : f.thermal.u16)
    if (v) ++nonzero, inside += v >= 21800 && v <= 25000;
  CHECK(nonzero > f.thermal.u16.size() / 2);
  CHECK(inside > nonzero * 95 / 100);

  size_t mf = 0;
  for (const char* split : {"train", "val", "test"}) {
    for (const auto& s : data::list_mf(t.path / "mf", split)) {
      auto m = data::load_mf(s);
      CHECK(m.rgb.width == 80);
      CHECK(m.rgb.height == 60);
      for (auto v : std::set<uint8_t>(m.label.begin(), m.label.end())) CHECK((v <= 4 || v == 6));
      ++mf;
    }
  }
  CHECK(mf == 4);
  CHECK(data::list_mf(t.path / "mf", "test_day").size() + data::list_mf(t.path / "mf", "test_night").size() ==
        data::list_mf(t.path / "mf", "test").size());
  auto vt = data::list_vistas(t.path / "vistas", "training");
  CHECK(vt.size() == 3);
  CHECK(data::list_vistas(t.path / "vistas", "validation").size() == 1);
  auto v = data::load_vistas(vt[0]);
  CHECK(v.rgb.width == 240);
  CHECK(*std::max_element(v.label.begin(), v.label.end()) <= data::kIgnore);
  std::string yaml = slurp(t.path / "camchain.yaml");
  for (const char* key : {"cam0:", "cam1:", "cam2:", "T_cn_cnm1", "distortion_model: radtan", "resolution: [80, 64]"})
    CHECK(yaml.find(key) != std::string::npos);
}

TEST_CASE("the thermal camera model: unproject inverts the radtan projection") {
  auto rig = synth::make_rig(1.0, 1);
  for (double y = 0; y < 512; y += 64)
    for (double x = 0; x < 640; x += 80) {
      auto n = rig.thermal.unproject({x, y});
      auto p = rig.thermal.project_normalised(n);
      CHECK(p.x == Approx(x).margin(1e-6));
      CHECK(p.y == Approx(y).margin(1e-6));
    }
  CHECK_THROWS_AS(synth::preset_by_name("huge"), UsageError);
}

TEST_CASE("synth replaces its own earlier output and refuses a foreign non-empty folder") {
  test::TempDir t("synout");
  render_tiny(t.path, 1);
  auto first = files_under(t.path);
  render_tiny(t.path, 2);  // other stamps: the old frames must be gone
  CHECK(files_under(t.path).size() == first.size());
  test::TempDir f("synforeign");
  std::ofstream(f.path / "mine.txt") << "keep me";
  CHECK_THROWS_WITH(render_tiny(f.path, 1), Catch::Contains("not a synth output"));
  CHECK(std::filesystem::exists(f.path / "mine.txt"));
}
