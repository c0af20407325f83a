// `heatnet demo --preset tiny`: the whole method end to end on the tiny synthetic world. Asserts
// what a world of a few frames can show: every stage lowers its loss, and the RGB-T HeatNet
// model beats the RGB teacher at night.
#include <catch2/catch.hpp>

#include <cstdio>

#include "heatnet/train/demo.hpp"
#include "train_fixture.hpp"

using namespace heatnet;

TEST_CASE("demo tiny: losses fall and HeatNet beats the RGB teacher at night") {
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
  const auto& teacher = r.rows[0];
  const auto& v6 = r.rows[7];
  INFO("RGB teacher night " << teacher.night.miou << ", HeatNet night " << v6.night.miou);
  CHECK(v6.night.miou > teacher.night.miou);
  CHECK(std::filesystem::exists(o.out / "runs" / "v6_stage2" / "samples" / "night.png"));
  CHECK(std::filesystem::exists(o.out / "table.md"));
}
