// camera_model: projection against cv::projectPoints, the 2x14 Jacobian against central
// differences, back-projection, the paper's initial guess, CALIB.json, and the synthetic rig.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "heatnet/calib/camera_model.hpp"
#include "heatnet/calib/opencv_bridge.hpp"
#include "heatnet/error.hpp"
#include "heatnet/synth/rig.hpp"

using namespace heatnet;
using namespace heatnet::calib;

namespace {

ThermalParams random_params(std::mt19937_64& g, double max_angle, ExpForm form = ExpForm::Full) {
  std::uniform_real_distribution<double> u(-1, 1);
  ThermalParams p;
  glm::dvec3 phi;
  do phi = {u(g), u(g), u(g)};
  while (glm::length(phi) < 0.1 || glm::length(phi) > 1);
  phi = glm::normalize(phi) * (max_angle * (0.5 + 0.5 * std::abs(u(g))));
  p.xi = {0.1 * u(g), 0.1 * u(g), 0.1 * u(g), phi.x, phi.y, phi.z};
  p.fx = 500 + 200 * u(g);
  p.fy = p.fx * (1 + 0.01 * u(g));
  p.cx = 320 + 20 * u(g);
  p.cy = 256 + 20 * u(g);
  p.dist = {0.4 * u(g), 0.2 * u(g), 0.005 * u(g), 0.005 * u(g)};
  p.form = form;
  return p;
}

// Points in front of the thermal camera, inside a ~90 degree field of view.
std::vector<glm::dvec3> random_points(std::mt19937_64& g, const ThermalParams& p, int n) {
  std::uniform_real_distribution<double> u(-1, 1), z(1.5, 40);
  std::vector<glm::dvec3> out;
  Pose T = p.pose();
  while (int(out.size()) < n) {
    double d = z(g);
    glm::dvec3 X(0.8 * u(g) * d, 0.6 * u(g) * d, d);
    glm::dvec3 Y = T.apply(X);
    if (Y.z > 0.5 && std::abs(Y.x / Y.z) < 0.9 && std::abs(Y.y / Y.z) < 0.7) out.push_back(X);
  }
  return out;
}

}  // namespace

TEST_CASE("camera_model: projection equals cv::projectPoints") {
  std::mt19937_64 g(23);
  for (double angle : {1e-6, 0.05, 0.2, 0.6}) {
    for (int trial = 0; trial < 10; ++trial) {
      ThermalParams p = random_params(g, angle);
      auto X = random_points(g, p, 200);
      auto ref = project_points_opencv(p, X);
      REQUIRE(ref.size() == X.size());
      double worst = 0;
      for (size_t i = 0; i < X.size(); ++i) {
        glm::dvec2 px;
        REQUIRE(project(p, X[i], px));
        worst = std::max(worst, std::max(std::abs(px.x - ref[i].x) / std::max(1.0, std::abs(ref[i].x)),
                                         std::abs(px.y - ref[i].y) / std::max(1.0, std::abs(ref[i].y))));
      }
      INFO("angle " << angle << " trial " << trial);
      CHECK(worst < 1e-9);
    }
  }
}

TEST_CASE("camera_model: points behind the thermal camera are refused") {
  ThermalParams p = initial_guess(13.0, 0.017, 640, 512);
  p.xi = {0, 0, 0, 0, 0, 0};
  glm::dvec2 px;
  CHECK(!project(p, {0, 0, -1}, px));
  CHECK(!project(p, {1, 1, 0}, px));
  CHECK(project(p, {0, 0, 1}, px));
}

TEST_CASE("camera_model: the 2x14 Jacobian equals central differences") {
  std::mt19937_64 g(29);
  for (ExpForm form : {ExpForm::Full, ExpForm::SmallAngle}) {
    for (double angle : {1e-5, 0.1, 0.3, 0.8}) {
      for (int trial = 0; trial < 5; ++trial) {
        ThermalParams p = random_params(g, angle, form);
        auto X = random_points(g, p, 20);
        const ParamVec v = p.to_vector();
        for (const auto& x : X) {
          glm::dvec2 px;
          Mat2x14 J;
          REQUIRE(project(p, x, px, &J));
          for (int k = 0; k < kNumParams; ++k) {
            // Relative steps for the intrinsics (hundreds of pixels), absolute for the rest.
            const double h = (k >= 6 && k < 10) ? 1e-6 * std::abs(v[k]) : 1e-6;
            ParamVec a = v, b = v;
            a[k] += h;
            b[k] -= h;
            glm::dvec2 pa, pb;
            REQUIRE(project(ThermalParams::from_vector(a, form), x, pa));
            REQUIRE(project(ThermalParams::from_vector(b, form), x, pb));
            glm::dvec2 fd = (pa - pb) / (2 * h);
            INFO("form " << int(form) << " angle " << angle << " param " << k);
            CHECK(std::abs(J[0][k] - fd.x) < 1e-6 * (1 + std::abs(fd.x)));
            CHECK(std::abs(J[1][k] - fd.y) < 1e-6 * (1 + std::abs(fd.y)));
          }
        }
      }
    }
  }
}

TEST_CASE("camera_model: distortion Jacobian and back-projection") {
  std::mt19937_64 g(31);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 50; ++i) {
    std::array<double, 4> d{0.4 * u(g), 0.2 * u(g), 0.01 * u(g), 0.01 * u(g)};
    glm::dvec2 xn(0.8 * u(g), 0.6 * u(g));
    std::array<std::array<double, 2>, 2> D;
    distort(xn, d, &D);
    const double h = 1e-7;
    for (int c = 0; c < 2; ++c) {
      glm::dvec2 a = xn, b = xn;
      a[c] += h;
      b[c] -= h;
      glm::dvec2 fd = (distort(a, d) - distort(b, d)) / (2 * h);
      CHECK(std::abs(D[0][c] - fd.x) < 1e-7);
      CHECK(std::abs(D[1][c] - fd.y) < 1e-7);
    }
  }
  Pinhole K = Pinhole::from_K({{{997.0, 0, 966.0}, {0, 996.8, 287.5}, {0, 0, 1}}}, "K_rgb");
  for (int i = 0; i < 50; ++i) {
    double uu = 960 + 900 * u(g), vv = 320 + 300 * u(g), D = 1 + 50 * std::abs(u(g));
    glm::dvec3 X = back_project(K, uu, vv, D);
    CHECK(X.z == D);
    CHECK(std::abs(K.fx * X.x / X.z + K.cx - uu) < 1e-9);
    CHECK(std::abs(K.fy * X.y / X.z + K.cy - vv) < 1e-9);
  }
  CHECK_THROWS_AS(Pinhole::from_K({{{997.0, 1.0, 966.0}, {0, 996.8, 287.5}, {0, 0, 1}}}, "K_rgb"), InputError);
}

TEST_CASE("camera_model: the paper's initial guess") {
  ThermalParams p = initial_guess(13.0, 0.017, 640, 512);
  CHECK(p.fx == Approx(13.0 / 0.017).epsilon(1e-15));
  CHECK(p.fy == p.fx);
  CHECK(p.cx == 320.0);
  CHECK(p.cy == 256.0);
  for (double x : p.xi) CHECK(x == 1e-4);
  for (double x : p.dist) CHECK(x == 1e-4);
  CHECK(p.form == ExpForm::Full);
  CHECK_THROWS_AS(initial_guess(0.0, 0.017, 640, 512), UsageError);
  ThermalParams q = initial_guess({{{508.45, 0, 313.48}, {0, 508.27, 250.80}, {0, 0, 1}}});
  CHECK(q.fx == 508.45);
  CHECK(q.cy == 250.80);
  CHECK(q.xi[3] == 1e-4);
}

TEST_CASE("camera_model: CALIB.json round trip and errors") {
  std::mt19937_64 g(37);
  for (int i = 0; i < 20; ++i) {
    CalibResult c;
    c.params = random_params(g, 0.5);
    c.final_loss = 0.125 + i;
    c.iterations = 8000;
    CalibResult back = from_calib_json(to_calib_json(c), "mem.json");
    for (int k = 0; k < 6; ++k) CHECK(std::abs(back.params.xi[k] - c.params.xi[k]) < 1e-12);
    CHECK(back.params.fx == c.params.fx);
    CHECK(back.params.fy == c.params.fy);
    CHECK(back.params.cx == c.params.cx);
    CHECK(back.params.cy == c.params.cy);
    CHECK(back.params.dist == c.params.dist);
    CHECK(back.final_loss == c.final_loss);
    CHECK(back.iterations == c.iterations);
  }
  auto dir = std::filesystem::temp_directory_path() / ("heatnet_calib_json_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  CalibResult c;
  c.params = random_params(g, 0.1);
  write_calib_json(dir / "CALIB.json", c);
  CalibResult back = read_calib_json(dir / "CALIB.json");
  CHECK(back.params.fx == c.params.fx);
  CHECK(!back.final_loss);
  CHECK_THROWS_AS(read_calib_json(dir / "missing.json"), InputError);
  std::filesystem::remove_all(dir);

  auto message = [](const std::string& text) {
    try {
      from_calib_json(text, "bad.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string K = R"("K_thermal": [[500, 0, 320], [0, 500, 256], [0, 0, 1]])";
  const std::string d = R"("dist_thermal": [0, 0, 0, 0])";
  const std::string T = R"("T_thermal_from_rgb": [[1, 0, 0, 0.1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])";
  CHECK(message("{" + K + "," + d + "," + T + "}") == "no error");
  CHECK(message("{" + K + "," + T + "}") == "bad.json: missing key \"dist_thermal\"");
  CHECK(message("{" + d + "," + T + "}") == "bad.json: missing key \"K_thermal\"");
  CHECK(message("{" + K + "," + d + "}") == "bad.json: missing key \"T_thermal_from_rgb\"");
  CHECK(message("{" + K + "," + d + R"(, "T_thermal_from_rgb": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})")
            .find("not a rotation") != std::string::npos);
  CHECK(message("{" + K + R"(, "dist_thermal": [0, 0, 0], )" + T + "}").find("dist_thermal") != std::string::npos);
  CHECK(message("{nope").find("bad.json: not JSON") == 0);
}

TEST_CASE("camera_model: the synthetic rig's calibration gives synth's own pixels") {
  for (uint64_t seed : {1u, 2u, 3u}) {
    synth::Rig rig = synth::make_rig(0.25, seed);
    ThermalParams p;
    p.xi = log_se3(rig.thermal_from_left);
    p.fx = rig.thermal.fx;
    p.fy = rig.thermal.fy;
    p.cx = rig.thermal.cx;
    p.cy = rig.thermal.cy;
    p.dist = rig.thermal.dist;
    Pinhole K{rig.left.fx, rig.left.fy, rig.left.cx, rig.left.cy};
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> depth(0.5, 80);
    const int W = rig.left.width, H = rig.left.height, tw = rig.thermal.width, th = rig.thermal.height;
    std::vector<float> dmap(size_t(W) * H);
    for (auto& v : dmap) v = float(depth(g));
    double worst = 0;
    long compared = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        double D = dmap[size_t(y) * W + x];
        glm::dvec2 ref, px;
        bool ok_ref = synth::left_to_thermal_pixel(rig, x, y, D, ref);
        bool ok = project(p, back_project(K, x, y, D), px);
        REQUIRE(ok == ok_ref);
        if (!ok) continue;
        worst = std::max(worst, glm::length(px - ref));
        ++compared;
      }
    INFO("seed " << seed);
    CHECK(compared > W * H / 2);
    CHECK(worst < 1e-9);

    // synth's warp of a thermal image, reproduced through this model with the same bilinear
    // rule: the same 16-bit pixels (a coordinate can differ by rounding, ~1e-12 px, so a count
    // may differ by one where a value lands on .5).
    std::vector<uint16_t> raw(size_t(tw) * th);
    for (int y = 0; y < th; ++y)
      for (int x = 0; x < tw; ++x) raw[size_t(y) * tw + x] = uint16_t(22300 + 37 * x + 53 * y + (x * y) % 101);
    auto warped = synth::warp_thermal_to_left(rig, raw, dmap);
    long off_by_one = 0, coverage_differs = 0, worse = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        glm::dvec2 q;
        uint16_t mine = 0;
        if (project(p, back_project(K, x, y, dmap[size_t(y) * W + x]), q) && q.x >= 0 && q.y >= 0 && q.x <= tw - 1 &&
            q.y <= th - 1) {
          int x0 = std::min(int(q.x), tw - 2), y0 = std::min(int(q.y), th - 2);
          double ax = q.x - x0, ay = q.y - y0;
          auto at = [&](int xx, int yy) { return double(raw[size_t(yy) * tw + xx]); };
          double v = (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) + ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
          mine = uint16_t(std::clamp(std::lround(v), 1l, 65535l));
        }
        uint16_t ref = warped[size_t(y) * W + x];
        if ((mine == 0) != (ref == 0)) ++coverage_differs;
        else if (mine != ref) (std::abs(int(mine) - int(ref)) == 1 ? off_by_one : worse)++;
      }
    CHECK(worse == 0);
    CHECK(coverage_differs <= 2);
    CHECK(off_by_one <= 2);
  }
}
