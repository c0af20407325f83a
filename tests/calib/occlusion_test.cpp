// Occlusion masking (calib/occlusion.hpp) on scenes whose occluded pixels are known: a box in
// front of a wall seen by a thermal camera to the right of the RGB one, and smooth surfaces.
#include <catch2/catch.hpp>
#include <cmath>

#include "heatnet/calib/occlusion.hpp"

using namespace heatnet;
using namespace heatnet::calib;

namespace {

constexpr int W = 120, H = 80, Wt = 80, Ht = 60;
const Pinhole K{200, 200, (W - 1) / 2.0, (H - 1) / 2.0};

ThermalParams thermal(double tx) {
  ThermalParams p;
  p.fx = p.fy = 100;
  p.cx = (Wt - 1) / 2.0;
  p.cy = (Ht - 1) / 2.0;
  p.xi = {tx, 0, 0, 0, 0, 0};
  return p;
}

// A wall at 20 m, a box at 5 m over columns [50, 70) and rows [20, 60).
std::vector<float> box_scene() {
  std::vector<float> d(size_t(W) * H, 20.0f);
  for (int y = 20; y < 60; ++y)
    for (int x = 50; x < 70; ++x) d[size_t(y) * W + x] = 5.0f;
  return d;
}

}  // namespace

TEST_CASE("occlusion: the wall just left of a box is hidden from a thermal camera 6 cm to the right") {
  const std::vector<float> d = box_scene();
  // T_thermal_from_rgb translates by -6 cm in x: the thermal camera's centre is at +6 cm.
  const auto m = occluded_pixels(d, W, H, K, thermal(-0.06), Wt, Ht);
  // The box's left edge lands 100 * 0.06 * (1/5 - 1/20) = 0.9 thermal pixels (1.8 RGB
  // pixels) left of where the wall behind it would: those wall pixels, plus the ones whose
  // bilinear taps reach the box, are hidden.
  int hidden_rows = 0;
  for (int y = 0; y < H; ++y) {
    int row_hidden = 0;
    for (int x = 0; x < W; ++x) {
      const bool box = y >= 20 && y < 60 && x >= 50 && x < 70;
      const bool near_left_edge = y >= 19 && y <= 60 && x >= 45 && x < 50;
      if (m[size_t(y) * W + x]) {
        INFO("x " << x << " y " << y);
        CHECK(!box);
        CHECK(near_left_edge);
        ++row_hidden;
      }
    }
    if (y >= 21 && y < 59) CHECK(row_hidden >= 2);
    hidden_rows += row_hidden > 0;
  }
  CHECK(hidden_rows >= 38);
  // Mirrored rig: the thermal camera to the left hides the wall right of the box instead.
  const auto mirrored = occluded_pixels(d, W, H, K, thermal(0.06), Wt, Ht);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < 70; ++x) CHECK(!mirrored[size_t(y) * W + x]);
  size_t right = 0;
  for (uint8_t v : mirrored) right += v;
  CHECK(right >= 2 * 38);
}

TEST_CASE("occlusion: nothing is hidden without a baseline, or on smooth surfaces") {
  // The same box seen from the RGB camera's own centre (a pure rotation): no parallax.
  ThermalParams rot = thermal(0);
  rot.xi = {0, 0, 0, 0.01, -0.02, 0.005};
  const auto none = occluded_pixels(box_scene(), W, H, K, rot, Wt, Ht);
  for (uint8_t v : none) CHECK(v == 0);
  // A ground plane 1.5 m below the camera (depth rising steeply towards the horizon) and a
  // wall slanted 70 degrees away, seen with the baseline: no surface hides itself.
  std::vector<float> ground(size_t(W) * H, 0.0f), slanted(size_t(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double v = (y - K.cy) / K.fy, u = (x - K.cx) / K.fx;
      if (v > 0.02) ground[size_t(y) * W + x] = float(1.5 / v);
      slanted[size_t(y) * W + x] = float(8 / (1 + 2.7 * u));  // z = 8 - 2.7 x: a plane
    }
  for (const auto* d : {&ground, &slanted}) {
    const auto m = occluded_pixels(*d, W, H, K, thermal(-0.06), Wt, Ht);
    size_t n = 0;
    for (uint8_t v : m) n += v;
    CHECK(n == 0);
  }
}

TEST_CASE("occlusion: without_occluded clears depth and RGB edges of the hidden pixels only") {
  const std::vector<float> d = box_scene();
  std::vector<float> grey(d.size()), th(size_t(Wt) * Ht);
  for (size_t i = 0; i < grey.size(); ++i) grey[i] = float(0.5 + 0.3 * std::sin(0.37 * double(i % W)) * std::cos(0.21 * double(i / W)));
  for (size_t i = 0; i < th.size(); ++i) th[i] = float(22000 + 100 * std::sin(0.3 * double(i % Wt)));
  const LossPair p = make_loss_pair(grey, d, W, H, th, Wt, Ht, 2.0);
  const LossPair q = without_occluded(p, K, thermal(-0.06));
  const auto m = occluded_pixels(d, W, H, K, thermal(-0.06), Wt, Ht);
  size_t hidden = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    if (m[i]) {
      ++hidden;
      CHECK(q.depth[i] == 0);
      CHECK(q.rgb_edge[i] == 0);
    } else {
      CHECK(q.depth[i] == p.depth[i]);
      // An edge is kept where its four neighbours kept their depth too (the image border
      // has no edges).
      const size_t x = i % W, y = i / W;
      const bool rim = x == 0 || y == 0 || x + 1 == size_t(W) || y + 1 == size_t(H) ||
                       !(q.depth[i - 1] > 0 && q.depth[i + 1] > 0 && q.depth[i - W] > 0 && q.depth[i + W] > 0);
      CHECK(q.rgb_edge[i] == (rim ? 0.0f : p.rgb_edge[i]));
    }
  }
  CHECK(hidden > 0);
  CHECK(q.thermal == p.thermal);
  CHECK(q.grey == p.grey);
}
