// The optical-axis coordinates: a rotation with the axis coordinates held leaves a far point
// on the RGB optical axis where it lands (to first order), the map inverts exactly, and the
// gradient transform is the chain rule (checked by central differences of a test function).
#include "heatnet/calib/axis_coordinates.hpp"

#include <catch2/catch.hpp>
#include <cmath>

namespace {

using namespace heatnet::calib;

ThermalParams rig() {
  ThermalParams p;
  p.xi = {-0.06, 0.001, 0.014, 0.017, -0.038, 0.006};
  p.fx = 508.4, p.fy = 508.3, p.cx = 313.5, p.cy = 250.8;
  p.dist = {-0.43, 0.187, 0.002, 0.0004};
  return p;
}

glm::dvec2 far_axis_point(const ThermalParams& p) {
  glm::dvec2 px;
  REQUIRE(project(p, {0, 0, 1e7}, px));
  return px;
}

}  // namespace

TEST_CASE("a rotation about x or y with the axis coordinates held keeps the optical axis's image") {
  const ThermalParams p = rig();
  const AxisCoordinates ax{true, p.fx, p.fy};
  const ParamVec v = ax.to_search(p.to_vector());
  const glm::dvec2 at = far_axis_point(p);
  for (size_t k : {size_t(3), size_t(4)}) {
    const double d = 2e-3;  // 0.11 degree: the image would move by about 1 px
    ParamVec moved = v;
    moved[k] += d;
    const glm::dvec2 held = far_axis_point(ThermalParams::from_vector(ax.to_params(moved)));
    ParamVec plain = p.to_vector();
    plain[k] += d;
    const glm::dvec2 free = far_axis_point(ThermalParams::from_vector(plain));
    // Held: only second-order terms remain (the axis is 2.4 degrees off and distorted there).
    CHECK(glm::length(held - at) < 0.05 * glm::length(free - at));
    CHECK(glm::length(free - at) > 0.9);
  }
}

TEST_CASE("the axis coordinates invert exactly and are off when disabled") {
  const ParamVec theta = rig().to_vector();
  const AxisCoordinates ax{true, 500, 490};
  const ParamVec back = ax.to_params(ax.to_search(theta));
  for (size_t k = 0; k < theta.size(); ++k) CHECK(back[k] == Approx(theta[k]).margin(1e-12));
  CHECK(ax.to_search(theta)[8] != theta[8]);
  const AxisCoordinates off{false, 500, 490};
  CHECK(off.to_search(theta) == theta);
  CHECK(off.gradient_to_search(theta) == theta);
}

TEST_CASE("the axis coordinates' gradient is the chain rule") {
  // f(theta) = sum_k w_k theta_k^2 (every parameter, so a missed term shows).
  ParamVec w;
  for (size_t k = 0; k < w.size(); ++k) w[k] = 0.5 + 0.1 * double(k);
  const auto f = [&](const ParamVec& theta) {
    double s = 0;
    for (size_t k = 0; k < theta.size(); ++k) s += w[k] * theta[k] * theta[k];
    return s;
  };
  const AxisCoordinates ax{true, 508.4, 508.3};
  const ParamVec theta = rig().to_vector();
  ParamVec g;
  for (size_t k = 0; k < g.size(); ++k) g[k] = 2 * w[k] * theta[k];
  const ParamVec gv = ax.gradient_to_search(g);
  const ParamVec v = ax.to_search(theta);
  for (size_t k = 0; k < v.size(); ++k) {
    const double h = 1e-2 * std::max(1.0, std::abs(v[k]));  // exact for a quadratic; large against rounding
    ParamVec a = v, b = v;
    a[k] += h;
    b[k] -= h;
    const double fd = (f(ax.to_params(a)) - f(ax.to_params(b))) / (2 * h);
    CHECK(gv[k] == Approx(fd).epsilon(1e-6).margin(1e-6));
  }
}
