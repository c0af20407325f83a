// The pair loader on synth's tiny output: batches are identical for a seed whatever the thread
// count, pair day with night, and carry the authors' crop geometry (scaled).
#include <catch2/catch.hpp>

#include "heatnet/data/loader.hpp"
#include "heatnet/error.hpp"
#include "heatnet/synth/synth.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;

TEST_CASE("pair loader: deterministic batches, day paired with night, shared crops") {
  test::TempDir t("loader");
  synth::SynthOptions o;
  o.out = t.path;
  o.preset = "tiny";
  synth::run_synth(o);
  auto all = data::list_freiburg_train(t.path / "freiburg" / "train", t.path / "freiburg_gt" / "train");
  std::vector<data::FreiburgSample> day, night;
  for (auto& s : all) (s.night ? night : day).push_back(s);
  REQUIRE(day.size() == 3);
  data::LoaderConfig c;
  c.batch = 2;
  c.seed = 4;
  c.preprocess = data::PreprocessConfig{}.scaled(0.125);
  auto take = [&](int threads, uint64_t seed) {
    c.threads = threads;
    c.seed = seed;
    data::PairLoader loader(day, night, c);
    std::vector<data::Batch> v;
    for (int i = 0; i < 3; ++i) v.push_back(loader.next());
    return v;
  };
  auto a = take(2, 4), b = take(1, 4), other = take(2, 5);
  for (int i = 0; i < 3; ++i) {
    CHECK(a[i].size == 2);
    CHECK(a[i].width == 80);
    CHECK(a[i].height == 40);
    CHECK(a[i].day_rgb.size() == size_t(2 * 3 * 40 * 80));
    CHECK(a[i].night_thermal.size() == size_t(2 * 40 * 80));
    CHECK(a[i].day_label.size() == size_t(2 * 40 * 80));
    CHECK(a[i].day_rgb == b[i].day_rgb);
    CHECK(a[i].night_rgb == b[i].night_rgb);
    CHECK(a[i].day_label == b[i].day_label);
  }
  CHECK(a[0].day_rgb != other[0].day_rgb);
  c.batch = 4;
  CHECK_THROWS_AS(data::PairLoader(day, night, c), InputError);
  day[0].label.clear();
  c.batch = 1;
  CHECK_THROWS_WITH(data::PairLoader(day, night, c), Catch::Contains("day frame without labels"));
}
