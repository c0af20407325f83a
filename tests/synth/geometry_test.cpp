// The geometry check: warping the thermal camera's view into the left RGB frame with
// the true calibration and depth puts its edges on the RGB edges (mean distance <= 0.5 px).
#include <catch2/catch.hpp>
#include <cmath>

#include "heatnet/synth/rig.hpp"
#include "heatnet/synth/synth.hpp"

using namespace heatnet;

namespace {
// Nearest-neighbour warp of the thermal labels into the left frame (255 = no coverage).
std::vector<uint8_t> warp_labels(const synth::Rig& rig, const std::vector<uint8_t>& tl, const std::vector<float>& depth) {
  int W = rig.left.width, H = rig.left.height, tw = rig.thermal.width, th = rig.thermal.height;
  std::vector<uint8_t> out(size_t(W) * H, 255);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      glm::dvec2 p;
      if (!synth::left_to_thermal_pixel(rig, x, y, depth[size_t(y) * W + x], p)) continue;
      int u = int(std::lround(p.x)), v = int(std::lround(p.y));
      if (u >= 0 && v >= 0 && u < tw && v < th) out[size_t(y) * W + x] = tl[size_t(v) * tw + u];
    }
  return out;
}
bool edge(const std::vector<uint8_t>& l, int W, int H, int x, int y) {
  uint8_t c = l[size_t(y) * W + x];
  return (x + 1 < W && l[size_t(y) * W + x + 1] != c) || (y + 1 < H && l[size_t(y + 1) * W + x] != c);
}
// Mean distance from each edge of `a` (inside coverage) to the nearest edge of `b`, capped at 6 px.
double mean_edge_distance(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int W, int H, int& n) {
  double sum = 0;
  n = 0;
  for (int y = 6; y < H - 7; ++y)
    for (int x = 6; x < W - 7; ++x) {
      bool covered = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) covered &= a[size_t(y + dy) * W + x + dx] != 255;
      if (!covered || !edge(a, W, H, x, y)) continue;
      double best = 6;
      for (int dy = -6; dy <= 6; ++dy)
        for (int dx = -6; dx <= 6; ++dx)
          if (edge(b, W, H, x + dx, y + dy)) best = std::min(best, std::sqrt(double(dx * dx + dy * dy)));
      sum += best;
      ++n;
    }
  return n ? sum / n : 99;
}
}  // namespace

TEST_CASE("thermal edges land on RGB edges with the true calibration, not with a wrong one") {
  // 4x supersampled thermal labels keep nearest-neighbour quantisation well under a pixel.
  auto f = synth::render_debug_frame("tiny", 11, false, 1, 4.0);
  const int W = f.rig.left.width, H = f.rig.left.height;
  int n = 0;
  double d_true = mean_edge_distance(warp_labels(f.rig, f.thermal_labels, f.depth), f.left_labels, W, H, n);
  INFO("true calibration: mean edge distance " << d_true << " px over " << n << " edge pixels");
  CHECK(n > 200);
  CHECK(d_true <= 0.5);

  auto wrong = f.rig;  // one degree of yaw (about 2 px here): what a bad calibration looks like
  double a = 1.0 * 3.14159265358979 / 180;
  glm::dmat3 yaw(std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a));
  wrong.thermal_from_left.R = yaw * wrong.thermal_from_left.R;
  double d_wrong = mean_edge_distance(warp_labels(wrong, f.thermal_labels, f.depth), f.left_labels, W, H, n);
  INFO("1 deg off: " << d_wrong << " px");
  CHECK(d_wrong > 2 * d_true);
  CHECK(d_wrong > 0.6);
}
