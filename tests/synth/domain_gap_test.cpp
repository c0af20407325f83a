// The domain gap the world must show: a nearest-mean-colour classifier fitted on day RGB does
// much worse at night, while the same classifier on thermal counts barely changes.
// Uses $HEATNET_SYNTH_DIR (a rendered preset, e.g. small) if set, else renders tiny.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "heatnet/data/classes.hpp"
#include "heatnet/data/freiburg.hpp"
#include "heatnet/synth/synth.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;
namespace fs = std::filesystem;

namespace {
constexpr int C = data::kNumClasses;

struct Means {
  std::array<std::array<double, 4>, C> sum{};  // r, g, b, thermal
  std::array<double, C> n{};
};

// The image's median thermal count: thermal offsets drift with ambient temperature (and with
// flat-field corrections on real cameras), so the probe also runs on counts relative to it.
double median_counts(const data::RgbtFrame& f) {
  std::vector<uint16_t> v;
  for (auto c : f.thermal.u16)
    if (c) v.push_back(c);
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Pixels with thermal coverage only, so both modalities see the same pixels.
void fit(Means& m, const data::RgbtFrame& f, bool relative) {
  double ref = relative ? median_counts(f) : 0;
  for (size_t i = 0; i < f.label.size(); ++i) {
    int c = f.label[i];
    if (c >= C || f.thermal.u16[i] == 0) continue;
    for (int k = 0; k < 3; ++k) m.sum[c][k] += f.rgb.u8[i * 3 + k];
    m.sum[c][3] += f.thermal.u16[i] - ref;
    m.n[c] += 1;
  }
}

// Confusion-matrix mIoU over classes 0..11 (as the authors score), ignore 13 excluded.
double miou(const std::vector<data::RgbtFrame>& frames, const Means& m, bool thermal, bool relative) {
  std::array<std::array<double, C>, C> conf{};
  for (const auto& f : frames) {
    double ref = relative ? median_counts(f) : 0;
    for (size_t i = 0; i < f.label.size(); ++i) {
      int c = f.label[i];
      if (c >= C || f.thermal.u16[i] == 0) continue;
      int best = 0;
      double bd = 1e300;
      for (int k = 0; k < C; ++k) {
        if (!m.n[k]) continue;
        double d = 0;
        if (thermal) d = std::pow(f.thermal.u16[i] - ref - m.sum[k][3] / m.n[k], 2);
        else
          for (int j = 0; j < 3; ++j) d += std::pow(f.rgb.u8[i * 3 + j] - m.sum[k][j] / m.n[k], 2);
        if (d < bd) bd = d, best = k;
      }
      conf[c][best] += 1;
    }
  }
  double total = 0;
  int classes = 0;
  for (int k = 0; k < data::kScoredClasses; ++k) {
    double tp = conf[k][k], fp = 0, fn = 0;
    for (int j = 0; j < C; ++j) fp += j == k ? 0 : conf[j][k], fn += j == k ? 0 : conf[k][j];
    if (tp + fp + fn == 0) continue;
    if (std::getenv("HEATNET_GAP_VERBOSE")) std::fprintf(stderr, "%s class %d iou %.3f\n", thermal ? "ir" : "rgb", k, tp / (tp + fp + fn));
    total += tp / (tp + fp + fn);
    ++classes;
  }
  return classes ? total / classes : 0;
}
}  // namespace

TEST_CASE("nearest-mean RGB breaks at night, thermal does not") {
  std::unique_ptr<test::TempDir> tmp;
  fs::path root;
  if (const char* env = std::getenv("HEATNET_SYNTH_DIR")) {
    root = env;
  } else {
    tmp = std::make_unique<test::TempDir>("gap");
    synth::SynthOptions o;
    o.out = root = tmp->path;
    o.preset = "tiny";
    o.seed = 2;
    synth::run_synth(o);
  }
  Means m, rel;
  for (const auto& s : data::list_freiburg_train(root / "freiburg" / "train", root / "freiburg_gt" / "train"))
    if (!s.night) {
      auto f = data::load_freiburg(s);
      fit(m, f, false);
      fit(rel, f, true);
    }
  std::vector<data::RgbtFrame> day, night;
  for (const auto& s : data::list_freiburg_test(root / "freiburg" / "test", "day")) day.push_back(data::load_freiburg(s));
  for (const auto& s : data::list_freiburg_test(root / "freiburg" / "test", "night")) night.push_back(data::load_freiburg(s));
  double rgb_day = miou(day, m, false, false), rgb_night = miou(night, m, false, false);
  double ir_day = miou(day, m, true, false), ir_night = miou(night, m, true, false);
  double rel_day = miou(day, rel, true, true), rel_night = miou(night, rel, true, true);
  WARN("nearest-mean mIoU (" << root.filename().string() << "): RGB day " << rgb_day << " night " << rgb_night
                             << "; thermal counts day " << ir_day << " night " << ir_night
                             << "; thermal minus image median day " << rel_day << " night " << rel_night);
  CHECK(rgb_night < 0.3 * rgb_day);
  CHECK(rel_night > 0.5 * rel_day);
}
