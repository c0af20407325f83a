#include <catch2/catch.hpp>
#include <fstream>
#include <functional>

#include "heatnet/data/freiburg.hpp"
#include "heatnet/data/mf.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/npy.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;
namespace fs = std::filesystem;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
void png(const fs::path& p, int w, int h, int c, int bits, int value = 1) {
  auto im = io::Image::make(w, h, c, bits);
  for (auto& v : im.u8) v = uint8_t(value);
  for (auto& v : im.u16) v = uint16_t(22000 + value);
  io::write_image(p, im);
}
// One drive of the train layout with one frame.
fs::path train_frame(const fs::path& root, const std::string& seq, const std::string& stamp, int tw = 8, int tbits = 16) {
  fs::path d = root / seq / "00";
  png(d / "fl_rgb" / ("fl_rgb_" + stamp + ".png"), 8, 4, 3, 8);
  png(d / "fl_ir_aligned" / ("fl_ir_aligned_" + stamp + ".png"), tw, 4, 1, tbits);
  return d;
}
}  // namespace

TEST_CASE("Freiburg train reader pairs frames, tells night from the path, finds labels") {
  test::TempDir tmp("frtrain");
  auto d = train_frame(tmp.path, "seq_00_day", "1570722156_9521770400");
  train_frame(tmp.path, "seq_01_night", "1570729614_4316866600");
  png(d / "fl_rgb_labels" / "fl_rgb_labels_1570722156_9521770400.png", 8, 4, 1, 8, 12);
  auto s = data::list_freiburg_train(tmp.path);
  REQUIRE(s.size() == 2);
  CHECK_FALSE(s[0].night);
  CHECK(s[1].night);
  CHECK(s[0].stamp == "1570722156_9521770400");
  CHECK(s[0].sequence == "seq_00_day/00");
  CHECK(s[1].label.empty());
  auto f = data::load_freiburg(s[0]);
  CHECK(f.rgb.width == 8);
  CHECK(f.thermal.bits == 16);
  CHECK(f.label == std::vector<uint8_t>(32, 12));
}

TEST_CASE("Freiburg readers stop on bad data with the file named") {
  test::TempDir tmp("frbad");
  CHECK(error_of([&] { data::list_freiburg_train(tmp.path / "nope"); }).find("nope: missing folder") != std::string::npos);
  CHECK(error_of([&] { data::list_freiburg_train(tmp.path); }).find("no seq_XX") != std::string::npos);

  auto d = train_frame(tmp.path / "a", "seq_00_day", "1_1", 6);  // thermal narrower than RGB
  auto s = data::list_freiburg_train(tmp.path / "a");
  CHECK(error_of([&] { data::load_freiburg(s[0]); }).find("fl_ir_aligned_1_1.png: size 6x4 does not match its RGB image 8x4") != std::string::npos);

  train_frame(tmp.path / "b", "seq_00_day", "2_2", 8, 8);  // 8-bit thermal
  s = data::list_freiburg_train(tmp.path / "b");
  CHECK(error_of([&] { data::load_freiburg(s[0]); }).find("wrong bit depth: 8-bit, expected 16-bit") != std::string::npos);

  d = train_frame(tmp.path / "c", "seq_00_day", "3_3");
  fs::remove(d / "fl_ir_aligned" / "fl_ir_aligned_3_3.png");
  CHECK(error_of([&] { data::list_freiburg_train(tmp.path / "c"); }).find("fl_ir_aligned_3_3.png: missing") != std::string::npos);

  d = train_frame(tmp.path / "e", "seq_00_day", "4_4");
  png(d / "fl_rgb_labels" / "fl_rgb_labels_4_4.png", 8, 4, 1, 8, 40);
  s = data::list_freiburg_train(tmp.path / "e");
  CHECK(error_of([&] { data::load_freiburg(s[0]); }).find("fl_rgb_labels_4_4.png: label id 40 out of range") != std::string::npos);

  std::ofstream(tmp.path / "junk.png") << "junk";
  CHECK(error_of([&] { data::load_fr13_label(tmp.path / "junk.png", 8, 4); }).find("junk.png: not a readable image") != std::string::npos);
}

TEST_CASE("Freiburg test reader takes int64 and uint8 .npy labels and checks them") {
  test::TempDir tmp("frtest");
  fs::path day = tmp.path / "day";
  png(day / "ImagesRGB" / "fl_ir_aligned_5_50_rgb.png", 4, 2, 3, 8);
  png(day / "ImagesIR" / "fl_ir_aligned_5_50_ir.png", 4, 2, 1, 16);
  std::vector<int64_t> ids = {0, 1, 2, 13, 12, 11, 10, 9};
  io::write_npy(day / "SegmentationClass" / "fl_ir_aligned_5_50_rgb.npy", {2, 4}, ids.data());
  auto s = data::list_freiburg_test(tmp.path, "day");
  REQUIRE(s.size() == 1);
  CHECK(s[0].stamp == "5_50");
  auto f = data::load_freiburg(s[0]);
  CHECK(f.label == std::vector<uint8_t>{0, 1, 2, 13, 12, 11, 10, 9});
  std::vector<uint8_t> u8 = {0, 1, 2, 3, 4, 5, 6, 7};
  io::write_npy(day / "SegmentationClass" / "fl_ir_aligned_5_50_rgb.npy", {2, 4}, u8.data());
  CHECK(data::load_freiburg(s[0]).label == u8);
  ids[3] = 14;
  io::write_npy(day / "SegmentationClass" / "fl_ir_aligned_5_50_rgb.npy", {2, 4}, ids.data());
  CHECK(error_of([&] { data::load_freiburg(s[0]); }).find("label id 14 out of range") != std::string::npos);
  io::write_npy(day / "SegmentationClass" / "fl_ir_aligned_5_50_rgb.npy", {4, 2}, ids.data());
  CHECK(error_of([&] { data::load_freiburg(s[0]); }).find("wrong shape") != std::string::npos);
  CHECK(error_of([&] { data::list_freiburg_test(tmp.path, "night"); }).find("night/ImagesRGB: missing folder") != std::string::npos);
  // The published IR names drop the stamp's trailing 0.
  fs::path night = tmp.path / "night";
  png(night / "ImagesRGB" / "fl_ir_aligned_7_8345710670_rgb.png", 4, 2, 3, 8);
  png(night / "ImagesIR" / "fl_ir_aligned_7_834571067_ir.png", 4, 2, 1, 16);
  io::write_npy(night / "SegmentationClass" / "fl_ir_aligned_7_8345710670_rgb.npy", {2, 4}, u8.data());
  auto n = data::list_freiburg_test(tmp.path, "night");
  REQUIRE(n.size() == 1);
  CHECK(n[0].thermal.filename() == "fl_ir_aligned_7_834571067_ir.png");
  CHECK(n[0].night);
}

TEST_CASE("MF reader follows the split lists and splits R,G,B,T") {
  test::TempDir tmp("mf");
  auto im = io::Image::make(2, 1, 4, 8);
  im.u8 = {1, 2, 3, 200, 4, 5, 6, 100};
  io::write_image(tmp.path / "images" / "00001N.png", im);
  auto lab = io::Image::make(2, 1, 1, 8);
  lab.u8 = {0, 4};
  io::write_image(tmp.path / "labels" / "00001N.png", lab);
  std::ofstream(tmp.path / "test_night.txt") << "00001N\n";
  auto s = data::list_mf(tmp.path, "test_night");
  REQUIRE(s.size() == 1);
  CHECK(s[0].night);
  auto f = data::load_mf(s[0]);
  CHECK(f.rgb.u8 == std::vector<uint8_t>{1, 2, 3, 4, 5, 6});
  CHECK(f.thermal.u8 == std::vector<uint8_t>{200, 100});
  CHECK(f.label == std::vector<uint8_t>{0, 4});
  std::ofstream(tmp.path / "train.txt") << "00002D\n";
  CHECK(error_of([&] { data::list_mf(tmp.path, "train"); }).find("00002D.png: missing") != std::string::npos);
  CHECK(error_of([&] { data::list_mf(tmp.path, "val"); }).find("val.txt: missing split list") != std::string::npos);
  lab.u8 = {0, 9};
  io::write_image(tmp.path / "labels" / "00001N.png", lab);
  CHECK(error_of([&] { data::load_mf(s[0]); }).find("MF label id 9 out of range") != std::string::npos);
}
