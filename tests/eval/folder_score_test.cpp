// Scoring folders of predictions against hand-computed confusion matrices: the Freiburg test
// layout (day / night by path, .npy labels, ignore 13, background 12 not scored, NaN classes,
// the combined mean), MF in both conventions, BDD's label map, and the command's errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <fstream>

#include "heatnet/eval/folder_score.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"
#include "io/temp_dir.hpp"
#include "support/run_command.hpp"

namespace fs = std::filesystem;
using namespace heatnet;
using namespace heatnet::eval;

namespace {

void write_ids_png(const fs::path& p, int w, int h, const std::vector<uint8_t>& ids) {
  fs::create_directories(p.parent_path());
  io::Image im = io::Image::make(w, h, 1, 8);
  im.u8 = ids;
  io::write_image(p, im);
}

void write_ids_npy(const fs::path& p, int w, int h, const std::vector<int64_t>& ids) {
  fs::create_directories(p.parent_path());
  io::write_npy<int64_t>(p, {h, w}, ids.data());
}

// Day:   truth 0 0 1 | 12 13 2     night: truth 0 0 9 | 9 3 13
//        pred  0 1 1 |  0  5 2            pred  0 0 9 | 0 3 9
// day: road TP1 FP1 (background read as road) FN1 = 1/3, sidewalk 1/2, building 1, rest NaN
//      (the pole predicted on an ignore pixel does not count); mIoU (1/3 + 1/2 + 1) / 3.
// night: road 2/3, person 1/2, curb 1; mIoU (2/3 + 1/2 + 1) / 3.
// combined: only road is seen in both splits: (1/3 + 2/3) / 2 = 0.5.
void write_freiburg_case(const fs::path& root) {
  write_ids_npy(root / "labels/day/SegmentationClass/a_rgb.npy", 3, 2, {0, 0, 1, 12, 13, 2});
  write_ids_npy(root / "labels/night/SegmentationClass/b_rgb.npy", 3, 2, {0, 0, 9, 9, 3, 13});
  write_ids_png(root / "labels/day/ImagesRGB/a_rgb.png", 3, 2, {7, 7, 7, 7, 7, 7});  // not a label: ignored
  write_ids_png(root / "pred/day/a.png", 3, 2, {0, 1, 1, 0, 5, 2});
  write_ids_png(root / "pred/night/b.png", 3, 2, {0, 0, 9, 0, 3, 9});
}

}  // namespace

TEST_CASE("Freiburg folders: one matrix per split, ignore and background, NaN classes, combined mean") {
  test::TempDir dir("eval");
  write_freiburg_case(dir.path);
  Protocol p = freiburg_protocol();
  FolderScore s = score_prediction_folders(dir.path / "pred", dir.path / "labels", p);
  CHECK(s.day_images == 1);
  CHECK(s.night_images == 1);
  CHECK(s.day.total() == 5);  // the ignore pixel is not counted
  CHECK(s.day.at(12, 0) == 1);
  ModelRow r = s.row("m", p);
  CHECK(r.day.iou[0] == Approx(1.0 / 3));
  CHECK(r.day.iou[1] == Approx(0.5));
  CHECK(r.day.iou[2] == Approx(1.0));
  CHECK(std::isnan(r.day.iou[5]));
  CHECK(r.day.miou == Approx((1.0 / 3 + 0.5 + 1.0) / 3));
  CHECK(r.night.iou[0] == Approx(2.0 / 3));
  CHECK(r.night.iou[9] == Approx(0.5));
  CHECK(r.night.iou[3] == Approx(1.0));
  CHECK(r.night.miou == Approx((2.0 / 3 + 0.5 + 1.0) / 3));
  CHECK(std::isnan(r.combined.iou[9]));
  CHECK(r.combined.miou == Approx(0.5));
}

TEST_CASE("predictions with one name in both splits are told apart by their path") {
  test::TempDir dir("eval-same-name");
  write_ids_npy(dir.path / "labels/day/SegmentationClass/x.npy", 2, 1, {0, 1});
  write_ids_npy(dir.path / "labels/night/SegmentationClass/x.npy", 2, 1, {0, 1});
  write_ids_png(dir.path / "pred/day/x_pred.png", 2, 1, {0, 1});
  write_ids_png(dir.path / "pred/night/x_pred.png", 2, 1, {1, 1});
  Protocol p = freiburg_protocol();
  ModelRow r = score_prediction_folders(dir.path / "pred", dir.path / "labels", p).row("m", p);
  CHECK(r.day.miou == Approx(1.0));
  CHECK(r.night.iou[1] == Approx(0.5));
  CHECK(r.night.iou[0] == Approx(0.0));
}

// MF truth 1 1 2 | 0 5 3 (car car person | unlabeled car_stop bike); 13-class predictions
// car car person | car background bicycle -> MF 1 1 2 | 1 0 3. car TP2 FP1 = 2/3, person 1,
// bike 1, unlabeled TP0 FP1 FN1 = 0. MFNet: (2/3 + 1 + 1) / 3; RTFNet adds unlabeled: / 4.
TEST_CASE("MF: predictions mapped to MF ids, MFNet's and RTFNet's means, day/night from the name") {
  test::TempDir dir("eval-mf");
  write_ids_png(dir.path / "labels/00001D.png", 3, 2, {1, 1, 2, 0, 5, 3});
  write_ids_png(dir.path / "pred/00001D.png", 3, 2, {10, 10, 9, 10, 12, 11});
  write_ids_png(dir.path / "labels/00002N.png", 1, 1, {2});
  write_ids_png(dir.path / "pred/00002N.png", 1, 1, {9});
  Protocol mfnet = mf_protocol(false), rtfnet = mf_protocol(true);
  FolderScore s = score_prediction_folders(dir.path / "pred", dir.path / "labels", mfnet);
  CHECK(s.day_images == 1);
  CHECK(s.night_images == 1);
  CHECK(s.row("m", mfnet).day.miou == Approx((2.0 / 3 + 1 + 1) / 3));
  CHECK(s.row("m", rtfnet).day.miou == Approx((0 + 2.0 / 3 + 1 + 1) / 4));
  CHECK(s.row("m", mfnet).night.miou == Approx(1.0));
}

// BDD truth (Cityscapes train ids) road wall unknown car rider bicycle -> 0 2 ignore 10 9 11;
// predictions road building fence car car bicycle: car TP1 FP1 = 1/2, person FN1 = 0, others 1.
TEST_CASE("BDD: Cityscapes train ids mapped to the 13 classes, 255 ignored, one forced split") {
  test::TempDir dir("eval-bdd");
  write_ids_png(dir.path / "labels/n1.png", 6, 1, {0, 3, 255, 13, 12, 18});
  write_ids_png(dir.path / "pred/n1.png", 6, 1, {0, 2, 4, 10, 10, 11});
  Protocol p = bdd_protocol();
  FolderScore s = score_prediction_folders(dir.path / "pred", dir.path / "labels", p, Condition::Night);
  CHECK(s.day_images == 0);
  ModelRow r = s.row("m", p);
  CHECK(std::isnan(r.day.miou));
  CHECK(std::isnan(r.combined.miou));
  CHECK(r.night.iou[10] == Approx(0.5));
  CHECK(r.night.iou[9] == Approx(0.0));
  CHECK(std::isnan(r.night.iou[4]));  // fence predicted on an unknown pixel only
  CHECK(r.night.miou == Approx((1 + 1 + 0.5 + 0 + 1) / 5.0));
}

TEST_CASE("bad folders: a missing prediction, a size mismatch, an id out of range") {
  test::TempDir dir("eval-bad");
  Protocol p = freiburg_protocol();
  write_ids_npy(dir.path / "labels/day/SegmentationClass/a.npy", 2, 1, {0, 1});
  fs::create_directories(dir.path / "pred");
  CHECK_THROWS_WITH(score_prediction_folders(dir.path / "pred", dir.path / "labels", p),
                    Catch::Contains("a.npy: no prediction named a"));
  write_ids_png(dir.path / "pred/a.png", 1, 1, {0});
  CHECK_THROWS_WITH(score_prediction_folders(dir.path / "pred", dir.path / "labels", p),
                    Catch::Contains("prediction is 1x1 but its label"));
  write_ids_png(dir.path / "pred/a.png", 2, 1, {0, 14});
  CHECK_THROWS_WITH(score_prediction_folders(dir.path / "pred", dir.path / "labels", p),
                    Catch::Contains("predicted id 14 outside 0..12"));
}

TEST_CASE("heatnet eval --predictions --labels prints the table and writes JSON, or one line and exit 2") {
  test::TempDir dir("eval-cli");
  write_freiburg_case(dir.path);
  const std::string heatnet = HEATNET_CLI;
  auto ok = test::run_command(heatnet + " eval --predictions " + (dir.path / "pred").string() + " --labels " +
                              (dir.path / "labels").string() + " --model mine --json " + (dir.path / "s.json").string());
  INFO(ok.output);
  REQUIRE(ok.status == 0);
  CHECK_THAT(ok.output, Catch::Contains("| mine | 61.1 | 72.2 | 50.0 |"));
  std::ifstream f(dir.path / "s.json");
  auto j = nlohmann::json::parse(f);
  CHECK(j["models"][0]["combined"]["miou"].get<double>() == Approx(0.5));
  auto bad = test::run_command(heatnet + " eval --predictions " + (dir.path / "nothing").string() + " --labels " +
                               (dir.path / "labels").string());
  CHECK(bad.status == 2);
  CHECK_THAT(bad.output, Catch::Contains("predictions folder does not exist"));
  CHECK(std::count(bad.output.begin(), bad.output.end(), '\n') == 1);
}
