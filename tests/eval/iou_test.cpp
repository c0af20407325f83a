// IoU from one confusion matrix per split, the Freiburg protocol's scored classes and ignore
// label, the day/night combination, and the reports.
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>

#include "heatnet/eval/confusion_matrix.hpp"
#include "heatnet/eval/report.hpp"

using namespace heatnet::eval;

TEST_CASE("IoU counts TP / (TP + FP + FN) over the whole split, ignore labels are skipped") {
  ConfusionMatrix m(3);
  std::vector<int32_t> truth{0, 0, 1, 1, 2, 7, 0};
  std::vector<int32_t> pred{0, 1, 1, 1, 0, 2, 0};  // label 7 = ignore: its prediction does not count
  m.add(truth, pred);
  CHECK(m.total() == 6);
  auto iou = m.iou();
  CHECK(iou[0] == Approx(2.0 / 4));  // TP 2, FN 1 (0->1), FP 1 (2->0)
  CHECK(iou[1] == Approx(2.0 / 3));  // TP 2, FP 1
  CHECK(iou[2] == 0.0);              // TP 0, FN 1
  REQUIRE_THROWS(m.add(std::vector<int32_t>{0}, std::vector<int32_t>{3}));
}

TEST_CASE("a class with an empty union is NaN and left out of the mean") {
  ConfusionMatrix m(3);
  m.add(std::vector<int32_t>{0, 1}, std::vector<int32_t>{0, 1});
  auto iou = m.iou();
  CHECK(std::isnan(iou[2]));
  CHECK(mean_iou(iou, {0, 1, 2}) == 1.0);
}

TEST_CASE("the Freiburg protocol scores classes 0-11, not background 12, and ignores 13") {
  Protocol p = freiburg_protocol();
  REQUIRE(p.scored.size() == 12);
  ConfusionMatrix m(p.classes);
  std::vector<uint8_t> truth, pred;
  for (int c = 0; c < 12; ++c) truth.push_back(uint8_t(c)), pred.push_back(uint8_t(c));
  truth.push_back(12), pred.push_back(0);   // background mistaken for road: hurts road's IoU
  truth.push_back(13), pred.push_back(5);   // ignore: no effect
  m.add(truth, pred);
  SplitScore s = score(m, p);
  CHECK(s.iou[0] == Approx(0.5));
  CHECK(s.miou == Approx((11 + 0.5) / 12));
}

TEST_CASE("combined is the per-class mean of day and night, then the mean") {
  Protocol p = freiburg_protocol();
  SplitScore day, night;
  day.iou.assign(13, 0.8);
  night.iou.assign(13, 0.4);
  day.iou[3] = NAN;  // curb never seen by day: NaN, left out of the mean
  SplitScore both = combine_day_night(day, night, p);
  CHECK(both.iou[0] == Approx(0.6));
  CHECK(std::isnan(both.iou[3]));
  CHECK(both.miou == Approx(0.6));
}

TEST_CASE("reports: a Markdown table in percent and JSON with nulls for NaN") {
  Protocol p = freiburg_protocol();
  ModelRow r;
  r.model = "HeatNet RGB-T";
  r.day.iou.assign(13, 0.708);
  r.day.miou = 0.708;
  r.night.iou.assign(13, 0.59);
  r.night.iou[4] = NAN;
  r.night.miou = 0.59;
  r.combined = combine_day_night(r.day, r.night, p);
  std::string md = markdown_table({r}, p, true);
  CHECK_THAT(md, Catch::Matchers::Contains("| HeatNet RGB-T | 70.8 | 59.0 |"));
  CHECK_THAT(md, Catch::Matchers::Contains("fence"));
  auto j = nlohmann::json::parse(json_report({r}, p));
  CHECK(j["models"][0]["night"]["iou"]["fence"].is_null());
  CHECK(j["models"][0]["day"]["miou"].get<double>() == Approx(0.708));
}
