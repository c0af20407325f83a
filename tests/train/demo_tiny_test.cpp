// `heatnet demo --preset tiny`: the whole method end to end on a small synthetic world (tiny's
// images, 12 frames a drive, 6 + 6 test frames). Asserts what that world can show: every stage
// lowers its loss, every model is scored above the class prior, the run folders hold their
// pictures, the RGB teacher loses more at night than the thermal teacher, and HeatNet (V6)
// beats the RGB teacher at night (measured: RGB teacher 13.4 / 10.1, thermal teacher
// 13.0 / 12.6, V6 12.7 / 12.3 mIoU % day / night). `heatnet demo --preset small` shows the rest.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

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
  auto row = [&](const std::string& prefix) {
    for (const auto& x : r.rows)
      if (x.model.rfind(prefix, 0) == 0) return x;
    FAIL("no row " << prefix);
    return r.rows[0];
  };
  const auto rgb_teacher = row("RGB teacher"), thermal_teacher = row("Thermal teacher"), v6 = row("V6");
  CHECK(rgb_teacher.day.miou - rgb_teacher.night.miou > std::abs(thermal_teacher.day.miou - thermal_teacher.night.miou));
  CHECK(v6.night.miou > rgb_teacher.night.miou + 0.01);
  for (const char* stage : {"rgb_teacher", "thermal_teacher", "v5_rgbt_da", "v6_stage1", "distilled_rgb"})
    CHECK(std::filesystem::exists(o.out / "configs" / (std::string(stage) + ".json")));
  CHECK(std::filesystem::exists(o.out / "runs" / "v6_stage2" / "samples" / "night.png"));
  CHECK(std::filesystem::exists(o.out / "table.md"));
}
