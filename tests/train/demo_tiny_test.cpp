// `heatnet demo --preset tiny`: the whole method end to end on the tiny synthetic world. Asserts
// what a world of three training frames and 2 + 2 test frames can show: every stage lowers its
// loss, every model is scored, and the run folders hold their pictures. The night ordering
// (HeatNet above the RGB teacher) does not show at this size: every model stays near the class
// prior (about 8-10 % mIoU day and night, measured); `heatnet demo --preset small` shows it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "heatnet/train/demo.hpp"
#include "train_fixture.hpp"

using namespace heatnet;

TEST_CASE("demo tiny: every stage runs from its config, lowers its loss and is scored") {
  train::DemoOptions o;
  o.preset = "tiny";
  o.out = test::scratch("demo");
  o.progress = false;
  auto r = train::run_demo(o);
  std::printf("%s\n", r.table.c_str());
  for (const auto& s : r.stages) {
    INFO(s.name << ": " << s.first_loss << " -> " << s.last_loss);
    CHECK(s.last_loss < s.first_loss);
  }
  REQUIRE(r.rows.size() == 9);
  REQUIRE(r.stages.size() == 9);  // M_D, M_N, V2-V5, V6 stage 1 and 2, distilled
  for (const auto& row : r.rows) {
    INFO(row.model);
    CHECK(std::isfinite(row.day.miou));
    CHECK(std::isfinite(row.night.miou));
    CHECK(row.combined.miou > 0.05);  // above the class prior: an all-road prediction scores about 3 %
  }
  for (const char* stage : {"rgb_teacher", "thermal_teacher", "v5_rgbt_da", "v6_stage1", "distilled_rgb"})
    CHECK(std::filesystem::exists(o.out / "configs" / (std::string(stage) + ".json")));
  CHECK(std::filesystem::exists(o.out / "runs" / "v6_stage2" / "samples" / "night.png"));
  CHECK(std::filesystem::exists(o.out / "table.md"));
}
