#pragma once
// The thermal camera model of the target-less calibration (issue 7, paper section IV-A):
// a point X in the left RGB camera frame goes to the thermal frame by T_thermal_from_rgb =
// exp(xi), then through a pinhole with radial-tangential distortion, exactly as OpenCV's
// cv::projectPoints with distCoeffs = (k1, k2, p1, p2):
//   x = Y.x / Y.z, y = Y.y / Y.z, r2 = x^2 + y^2, radial = 1 + k1 r2 + k2 r2^2
//   xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2),  yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
//   u = fx xd + cx,  v = fy yd + cy
// The distortion polynomial has one home, synth::Camera::project_normalised (the synthetic
// rig renders with it); this layer calls it and adds the derivatives.
//
// The 14 parameters, in this order everywhere (vectors, Jacobian columns, the GPU loss):
//   0-5  xi = [rho_x rho_y rho_z phi_x phi_y phi_z] (se3.hpp), 6-9 fx fy cx cy,
//   10-13 k1 k2 p1 p2.
// Pixel coordinates follow OpenCV and synth: integer coordinates are pixel centres.
#include <array>
#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>

#include "heatnet/calib/se3.hpp"

namespace heatnet::calib {

constexpr int kNumParams = 14;
using ParamVec = std::array<double, kNumParams>;
using Mat2x14 = std::array<std::array<double, kNumParams>, 2>;  // row-major: [u|v][param]

struct ThermalParams {
  Vec6 xi{};                          // T_thermal_from_rgb = exp(xi)
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 4> dist{};       // k1 k2 p1 p2
  ExpForm form = ExpForm::Full;       // how xi becomes a pose (not one of the 14 parameters)

  ParamVec to_vector() const;
  static ThermalParams from_vector(const ParamVec& p, ExpForm form = ExpForm::Full);
  Pose pose() const { return exp_se3(xi, form); }
  // 3x3 row-major [[fx, 0, cx], [0, fy, cy], [0, 0, 1]].
  std::array<std::array<double, 3>, 3> K() const;
};

// Projects X (left RGB frame) into thermal pixels. Returns false (and leaves `pixel` and `J`
// unspecified) when the point is not in front of the thermal camera (z <= min_z).
// With J, also the analytic d(u, v) / d(14 parameters) at these parameters.
bool project(const ThermalParams& p, glm::dvec3 X_rgb, glm::dvec2& pixel, Mat2x14* J = nullptr,
             double min_z = 1e-6);

// Distortion alone on normalised coordinates (fx = fy = 1, cx = cy = 0), with the 2x2
// Jacobian d(xd, yd)/d(x, y) (row-major) if asked.
glm::dvec2 distort(glm::dvec2 xn, const std::array<double, 4>& dist,
                   std::array<std::array<double, 2>, 2>* d_dxn = nullptr);

// A pinhole without distortion (the rectified RGB camera): X = D K^-1 [u v 1]^T.
struct Pinhole {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  // From a 3x3 row-major K; throws InputError naming `what` if it has skew or a bad last row.
  static Pinhole from_K(const std::array<std::array<double, 3>, 3>& K, const std::string& what);
};
glm::dvec3 back_project(const Pinhole& K_rgb, double u, double v, double depth);

// The paper's initialisation: fx = fy = focal_mm / pixel_pitch_mm, (cx, cy) = (width, height) / 2
// (the paper's "resolution / 2", not the (w - 1) / 2 pixel-centre middle), and every other
// parameter (all of xi, k1 k2 p1 p2) 1e-4.
ThermalParams initial_guess(double focal_mm, double pixel_pitch_mm, int width, int height);
// The same with a given K_thermal: its fx fy cx cy, the rest 1e-4.
ThermalParams initial_guess(const std::array<std::array<double, 3>, 3>& K_thermal);

// CALIB.json: {"K_thermal": 3x3, "dist_thermal": [k1, k2, p1, p2], "T_thermal_from_rgb": 4x4
// (metres), "final_loss": x, "iterations": n}, matrices as row-major nested arrays (the layout
// of synth's calibration.json). T is always the full exp(xi), a proper rigid transform, also
// for ExpForm::SmallAngle (whose I + xi^ is no rotation; the two agree to first order).
// `heatnet calibrate` adds "K_rgb" (3x3) and "baseline_m", which `heatnet align` needs.
struct CalibResult {
  ThermalParams params;
  std::optional<Pinhole> K_rgb;
  std::optional<double> baseline_m;
  std::optional<double> final_loss;
  std::optional<long long> iterations;
};
std::string to_calib_json(const CalibResult& c);
// Reads the text of a CALIB.json; `source` (a path) names the file in errors. Every problem
// (not JSON, a missing or mis-shaped key, a K with skew, a T whose 3x3 part is not a rotation
// to 1e-6) throws one InputError naming `source` and the key. xi = log(T), form Full.
CalibResult from_calib_json(const std::string& text, const std::string& source);
void write_calib_json(const std::filesystem::path& path, const CalibResult& c);
CalibResult read_calib_json(const std::filesystem::path& path);

}  // namespace heatnet::calib
