#include <catch2/catch.hpp>
#include <functional>

#include "heatnet/data/classes.hpp"
#include "heatnet/data/rgb_sets.hpp"
#include "heatnet/error.hpp"
#include <fstream>

#include "io/palette_png.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;
namespace fs = std::filesystem;

namespace {
void write(const fs::path& p, int c, std::vector<uint8_t> v) {
  auto im = io::Image::make(2, 2, c, 8);
  im.u8 = std::move(v);
  io::write_image(p, im);
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("Vistas reader maps v1.2 ids to the 13 classes, both label layouts") {
  test::TempDir tmp("vistas");
  write(tmp.path / "training" / "images" / "a.jpg", 3, std::vector<uint8_t>(12, 90));
  // Vistas v1.2 labels are palettised PNGs: the reader must give the indices, not colours.
  std::string png = test::palette_png(2, 2, {13, 2, 27, 65}, 66);
  fs::create_directories(tmp.path / "training" / "v1.2" / "labels");
  std::ofstream(tmp.path / "training" / "v1.2" / "labels" / "a.png", std::ios::binary).write(png.data(), std::streamsize(png.size()));
  auto s = data::list_vistas(tmp.path, "training");
  REQUIRE(s.size() == 1);
  CHECK(data::load_vistas(s[0]).label == std::vector<uint8_t>{data::kRoad, data::kCurb, data::kSky, data::kIgnore});
  write(tmp.path / "validation" / "images" / "b.jpg", 3, std::vector<uint8_t>(12, 90));
  write(tmp.path / "validation" / "labels" / "b.png", 1, {66, 0, 0, 0});
  s = data::list_vistas(tmp.path, "validation");
  CHECK(error_of([&] { data::load_vistas(s[0]); }).find("b.png: label id 66 is not a Vistas v1.2 id") != std::string::npos);
  CHECK(error_of([&] { data::list_vistas(tmp.path, "testing"); }).find("testing/images: missing folder") != std::string::npos);
}

TEST_CASE("BDD reader handles the current and the legacy layout") {
  test::TempDir tmp("bdd");
  write(tmp.path / "images" / "10k" / "val" / "x.jpg", 3, std::vector<uint8_t>(12, 50));
  write(tmp.path / "labels" / "sem_seg" / "masks" / "val" / "x.png", 1, {0, 3, 18, 255});
  auto s = data::list_bdd(tmp.path, "val");
  REQUIRE(s.size() == 1);
  CHECK(data::load_bdd(s[0]).label == std::vector<uint8_t>{data::kRoad, data::kBuilding, data::kBicycle, data::kIgnore});

  test::TempDir old("bddold");
  write(old.path / "seg" / "images" / "train" / "y.jpg", 3, std::vector<uint8_t>(12, 50));
  write(old.path / "seg" / "labels" / "train" / "y_train_id.png", 1, {11, 12, 13, 19});
  s = data::list_bdd(old.path, "train");
  REQUIRE(s.size() == 1);
  CHECK(error_of([&] { data::load_bdd(s[0]); }).find("y_train_id.png: label id 19 is not a BDD train id") != std::string::npos);
  write(old.path / "seg" / "labels" / "train" / "y_train_id.png", 1, {11, 12, 13, 255});
  CHECK(data::load_bdd(s[0]).label == std::vector<uint8_t>{data::kPerson, data::kPerson, data::kCar, data::kIgnore});
  write(old.path / "seg" / "images" / "train" / "z.jpg", 3, std::vector<uint8_t>(12, 50));
  CHECK(error_of([&] { data::list_bdd(old.path, "train"); }).find("z_train_id.png: missing") != std::string::npos);
}
