// calib::stereo_depth on a textured far plane with a textured square in front of it: depth
// inside the square is f b / disparity; the far plane (1 px of disparity) has none, and (all
// but a stray few) no background pixel takes the square's depth.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>

#include "heatnet/calib/drive.hpp"

using namespace heatnet::calib;

TEST_CASE("stereo_depth: metric depth inside a near square, none for far matches, no fattening") {
  const int W = 160, H = 96;
  const double f = 100, b = 0.5;
  std::mt19937 g(7);
  std::uniform_int_distribution<int> u(30, 225);
  // Texture in left-image coordinates; the right image sees x - disparity.
  std::vector<uint8_t> tex_far(size_t(W + 64) * H), tex_near(size_t(W + 64) * H);
  for (auto& v : tex_far) v = uint8_t(u(g));
  for (auto& v : tex_near) v = uint8_t(u(g));
  auto near = [](int x, int y) { return x >= 60 && x < 110 && y >= 25 && y < 70; };
  const int d_far = 1, d_near = 10;  // 100 m and 5 m
  std::vector<uint8_t> left(size_t(W) * H), right(size_t(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      left[size_t(y) * W + x] = near(x, y) ? tex_near[size_t(y) * (W + 64) + x] : tex_far[size_t(y) * (W + 64) + x];
      // Right pixel xr shows the left pixel xr + d of whichever surface is in front there.
      const int xn = x + d_near, xf = x + d_far;
      right[size_t(y) * W + x] = xn < W && near(xn, y) ? tex_near[size_t(y) * (W + 64) + xn] : tex_far[size_t(y) * (W + 64) + xf];
    }
  const std::vector<float> depth = stereo_depth(left, right, W, H, f, b);
  int inside = 0, good = 0;
  for (int y = 30; y < 65; ++y)
    for (int x = 65; x < 105; ++x) {
      ++inside;
      good += std::abs(depth[size_t(y) * W + x] - 5.0f) < 0.1f;
    }
  CHECK(good > 0.9 * inside);
  // No depth on the far plane (1 px of disparity), and none outside the square: the matcher's
  // fattening of the near square into the background is cut off by the rim.
  int far_depth = 0, fattened = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float d = depth[size_t(y) * W + x];
      if (near(x, y) || !(d > 0)) continue;
      ++far_depth;
      fattened += std::abs(d - 5.0f) < 1.0f;
    }
  // The matcher alone fattens by about its half block (2 px) along the square's 45-row sides.
  CHECK(fattened <= 5);
  CHECK(far_depth - fattened == 0);
}

TEST_CASE("fill_depth_rows: a gap gets the farther of its ends, leading and trailing gaps their neighbour, empty rows stay empty") {
  const int W = 8, H = 3;
  std::vector<float> d = {0, 0, 4, 0, 0, 9, 0, 0,   // leading gap, inner gap (4 | 9), trailing gap
                          0, 0, 0, 0, 0, 0, 0, 0,   // no depth at all
                          2, 0, 3, 3, 0, 0, 0, 5};  // two inner gaps
  fill_depth_rows(d, W, H);
  const std::vector<float> want = {4, 4, 4, 9, 9, 9, 9, 9,  //
                                   0, 0, 0, 0, 0, 0, 0, 0,  //
                                   2, 3, 3, 3, 5, 5, 5, 5};
  CHECK(d == want);
  std::vector<float> bad(5);
  CHECK_THROWS(fill_depth_rows(bad, W, H));
}
