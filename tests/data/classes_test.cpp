#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "heatnet/data/classes.hpp"

using namespace heatnet::data;

// ../shared/reference beside the repository (absent outside the project's machines).
static std::filesystem::path reference_dir() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().parent_path() / "shared" / "reference";
}

TEST_CASE("the Vistas map matches reference/vistas_to_freiburg13.tsv row by row") {
  auto tsv = reference_dir() / "vistas_to_freiburg13.tsv";
  if (!std::filesystem::exists(tsv)) {
    WARN("no " << tsv << ": checking the embedded table only");
    CHECK(vistas_to_fr13(13) == kRoad);
    return;
  }
  std::ifstream in(tsv);
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    int id, fr;
    std::string name, fr_name;
    s >> id >> name >> fr >> fr_name;
    INFO(line);
    CHECK(vistas_to_fr13(id) == fr);
    CHECK(vistas_name(id) == name);
    ++rows;
  }
  CHECK(rows == kVistasClasses);
  CHECK(vistas_to_fr13(65) == kIgnore);
  CHECK(vistas_to_fr13(66) == kIgnore);
  CHECK(vistas_to_fr13(-1) == kIgnore);
}

TEST_CASE("the 13 classes, palette and BDD/MF maps follow REFERENCE.md") {
  const auto& c = fr13_classes();
  CHECK(c[kRoad].rgb == std::array<uint8_t, 3>{70, 70, 70});
  CHECK(c[kSidewalk].rgb == std::array<uint8_t, 3>{244, 35, 232});
  CHECK(c[kBuilding].rgb == std::array<uint8_t, 3>{128, 64, 128});
  CHECK(c[kFence].rgb == std::array<uint8_t, 3>{0, 255, 255});
  CHECK(c[kPole].rgb == std::array<uint8_t, 3>{255, 165, 0});
  CHECK(c[kSky].rgb == std::array<uint8_t, 3>{70, 130, 180});
  CHECK(c[kPerson].rgb == std::array<uint8_t, 3>{220, 20, 60});
  CHECK(c[kCar].rgb == std::array<uint8_t, 3>{0, 255, 0});
  CHECK(c[kBicycle].rgb == std::array<uint8_t, 3>{190, 153, 153});
  CHECK(c[kBackground].rgb == std::array<uint8_t, 3>{0, 0, 0});
  CHECK(c[kIgnore].name == "ignore");

  const uint8_t bdd[19] = {0, 1, 2, 2, 4, 5, 5, 5, 6, 7, 8, 9, 9, 10, 10, 10, 10, 11, 11};
  for (int i = 0; i < 19; ++i) CHECK(bdd_to_fr13(i) == bdd[i]);
  CHECK(bdd_to_fr13(255) == kIgnore);
  for (int i = 0; i < 19; ++i) CHECK(bdd_to_fr13(i) != kCurb);  // nothing maps to curb

  CHECK(fr13_to_mf(kCurb) == 4);
  CHECK(fr13_to_mf(kPerson) == 2);
  CHECK(fr13_to_mf(kCar) == 1);
  CHECK(fr13_to_mf(kBicycle) == 3);
  for (int i : {0, 1, 2, 4, 5, 6, 7, 8, 12, 13}) CHECK(fr13_to_mf(i) == 0);
  CHECK(mf_name(4) == "curve");
  CHECK(mf_name(8) == "bump");
}
