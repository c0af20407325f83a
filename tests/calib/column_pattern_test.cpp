// thermal_column_pattern (calib/drive.hpp): a fixed column pattern under moving scenes.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "heatnet/calib/drive.hpp"

using namespace heatnet::calib;

TEST_CASE("thermal_column_pattern: recovers a sensor's fixed column offsets under scenes that move") {
  const int W = 96, H = 40, frames = 60;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  std::vector<double> truth(W);
  for (double& c : truth) c = 4 * n(rng);
  std::vector<std::vector<float>> images;
  for (int f = 0; f < frames; ++f) {
    std::vector<float> im(size_t(W) * H);
    const double shift = 7.3 * f;  // objects pass across the view: a warm bar, a smooth slope
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double u = std::fmod(x + shift, 50.0);
        const double scene = 22300 + 3 * x + 8 * y + (u > 20 && u < 28 ? 150 : 0) + 6 * n(rng);
        im[size_t(y) * W + x] = float(scene + truth[size_t(x)]);
      }
    images.push_back(im);
  }
  const std::vector<float> p = thermal_column_pattern(images, W, H);
  REQUIRE(p.size() == size_t(W));
  // The pattern is known up to its smooth part (taken off with the scene's): compare the
  // column-to-column steps, which are what the loss's gradients see. Taking the estimate off
  // leaves under a tenth of their energy (about 0.09 here: noise and the passing bar).
  double before = 0, after = 0;
  for (int x = 1; x < W; ++x) {
    const double a = truth[size_t(x)] - truth[size_t(x) - 1];
    const double b = a - (double(p[size_t(x)]) - p[size_t(x) - 1]);
    before += a * a;
    after += b * b;
  }
  INFO("step energy left " << after / before);
  CHECK(after < 0.1 * before);
  CHECK_THROWS(thermal_column_pattern({std::vector<float>(10)}, W, H));
}
