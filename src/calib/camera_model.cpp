#include "heatnet/calib/camera_model.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"

namespace heatnet::calib {

ParamVec ThermalParams::to_vector() const {
  return {xi[0], xi[1], xi[2], xi[3], xi[4], xi[5], fx, fy, cx, cy, dist[0], dist[1], dist[2], dist[3]};
}

ThermalParams ThermalParams::from_vector(const ParamVec& v, ExpForm f) {
  ThermalParams p;
  for (int i = 0; i < 6; ++i) p.xi[i] = v[i];
  p.fx = v[6];
  p.fy = v[7];
  p.cx = v[8];
  p.cy = v[9];
  for (int i = 0; i < 4; ++i) p.dist[i] = v[10 + i];
  p.form = f;
  return p;
}

std::array<std::array<double, 3>, 3> ThermalParams::K() const { return {{{fx, 0, cx}, {0, fy, cy}, {0, 0, 1}}}; }

glm::dvec2 distort(glm::dvec2 xn, const std::array<double, 4>& dist, std::array<std::array<double, 2>, 2>* D) {
  // The value from synth's camera (the one implementation of the polynomial): with fx = fy = 1
  // and cx = cy = 0 it returns (1 * xd + 0, 1 * yd + 0), which is xd, yd exactly.
  synth::Camera unit;
  unit.fx = unit.fy = 1;
  unit.cx = unit.cy = 0;
  unit.dist = dist;
  const glm::dvec2 xd = unit.project_normalised(xn);
  if (D) {
    const auto [k1, k2, p1, p2] = dist;
    const double x = xn.x, y = xn.y, r2 = x * x + y * y;
    const double radial = 1 + k1 * r2 + k2 * r2 * r2;
    const double g = 2 * (k1 + 2 * k2 * r2);  // d radial / d r2 * 2
    (*D)[0][0] = radial + g * x * x + 2 * p1 * y + 6 * p2 * x;
    (*D)[0][1] = g * x * y + 2 * p1 * x + 2 * p2 * y;
    (*D)[1][0] = g * x * y + 2 * p1 * x + 2 * p2 * y;
    (*D)[1][1] = radial + g * y * y + 6 * p1 * y + 2 * p2 * x;
  }
  return xd;
}

bool project(const ThermalParams& p, glm::dvec3 X, glm::dvec2& pixel, Mat2x14* J, double min_z) {
  Mat36 dY;
  const glm::dvec3 Y = transform(p.xi, X, J ? &dY : nullptr, p.form);
  if (!(Y.z > min_z)) return false;
  const double iz = 1 / Y.z, x = Y.x * iz, y = Y.y * iz;
  std::array<std::array<double, 2>, 2> D;
  const glm::dvec2 xd = distort({x, y}, p.dist, J ? &D : nullptr);
  pixel = {p.fx * xd.x + p.cx, p.fy * xd.y + p.cy};
  if (!J) return true;
  // d(x, y)/dY = [[1/z, 0, -x/z], [0, 1/z, -y/z]]; d(u, v)/dY = diag(fx, fy) D d(x, y)/dY.
  double dn[2][3] = {{iz, 0, -x * iz}, {0, iz, -y * iz}};
  double f[2] = {p.fx, p.fy};
  for (int r = 0; r < 2; ++r) {
    double duv_dY[3];
    for (int c = 0; c < 3; ++c) duv_dY[c] = f[r] * (D[r][0] * dn[0][c] + D[r][1] * dn[1][c]);
    for (int k = 0; k < 6; ++k) (*J)[r][k] = duv_dY[0] * dY[0][k] + duv_dY[1] * dY[1][k] + duv_dY[2] * dY[2][k];
    for (int k = 6; k < kNumParams; ++k) (*J)[r][k] = 0;
  }
  const double r2 = x * x + y * y;
  (*J)[0][6] = xd.x;
  (*J)[0][8] = 1;
  (*J)[1][7] = xd.y;
  (*J)[1][9] = 1;
  (*J)[0][10] = p.fx * x * r2;
  (*J)[0][11] = p.fx * x * r2 * r2;
  (*J)[0][12] = p.fx * 2 * x * y;
  (*J)[0][13] = p.fx * (r2 + 2 * x * x);
  (*J)[1][10] = p.fy * y * r2;
  (*J)[1][11] = p.fy * y * r2 * r2;
  (*J)[1][12] = p.fy * (r2 + 2 * y * y);
  (*J)[1][13] = p.fy * 2 * x * y;
  return true;
}

Pinhole Pinhole::from_K(const std::array<std::array<double, 3>, 3>& K, const std::string& what) {
  if (K[0][1] != 0 || K[1][0] != 0 || K[2][0] != 0 || K[2][1] != 0 || K[2][2] != 1)
    throw InputError(what + ": expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew)");
  if (!(K[0][0] > 0) || !(K[1][1] > 0)) throw InputError(what + ": focal lengths must be positive");
  return {K[0][0], K[1][1], K[0][2], K[1][2]};
}

glm::dvec3 back_project(const Pinhole& K, double u, double v, double depth) {
  // Written as synth::left_to_thermal_pixel writes it, so both give the same bits.
  glm::dvec3 ray{(u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0};
  return ray * depth;
}

ThermalParams initial_guess(double focal_mm, double pixel_pitch_mm, int width, int height) {
  if (!(focal_mm > 0) || !(pixel_pitch_mm > 0) || width <= 0 || height <= 0)
    throw UsageError("initial guess: focal_mm, pixel_pitch_mm, width and height must be positive");
  const double f = focal_mm / pixel_pitch_mm;
  return initial_guess({{{f, 0, width / 2.0}, {0, f, height / 2.0}, {0, 0, 1}}});
}

ThermalParams initial_guess(const std::array<std::array<double, 3>, 3>& K) {
  ThermalParams p;
  p.xi.fill(1e-4);
  p.dist.fill(1e-4);
  p.fx = K[0][0];
  p.fy = K[1][1];
  p.cx = K[0][2];
  p.cy = K[1][2];
  return p;
}

namespace {

using nlohmann::json;

const json& key(const json& j, const char* k, const std::string& source) {
  auto it = j.find(k);
  if (it == j.end()) throw InputError(source + ": missing key \"" + k + "\"");
  return *it;
}

template <size_t R, size_t C>
std::array<std::array<double, C>, R> matrix(const json& j, const char* k, const std::string& source) {
  const json& m = key(j, k, source);
  auto bad = [&] {
    return InputError(source + ": key \"" + k + "\" must be a " + std::to_string(R) + "x" + std::to_string(C) +
                      " array of rows of numbers");
  };
  if (!m.is_array() || m.size() != R) throw bad();
  std::array<std::array<double, C>, R> out;
  for (size_t r = 0; r < R; ++r) {
    if (!m[r].is_array() || m[r].size() != C) throw bad();
    for (size_t c = 0; c < C; ++c) {
      if (!m[r][c].is_number()) throw bad();
      out[r][c] = m[r][c].get<double>();
    }
  }
  return out;
}

}  // namespace

std::string to_calib_json(const CalibResult& c) {
  const auto K = c.params.K();
  const Mat4 T = to_matrix(exp_se3(c.params.xi, ExpForm::Full));
  json j = {
      {"frames", "OpenCV: x right, y down, z forward; T_thermal_from_rgb maps left RGB points to thermal, metres"},
      {"K_thermal", {K[0], K[1], K[2]}},
      {"dist_thermal", c.params.dist},
      {"distortion_model", "radtan (OpenCV k1 k2 p1 p2)"},
      {"T_thermal_from_rgb", {T[0], T[1], T[2], T[3]}},
  };
  if (c.K_rgb) j["K_rgb"] = {{c.K_rgb->fx, 0, c.K_rgb->cx}, {0, c.K_rgb->fy, c.K_rgb->cy}, {0, 0, 1}};
  if (c.baseline_m) j["baseline_m"] = *c.baseline_m;
  if (c.final_loss) j["final_loss"] = *c.final_loss;
  if (c.iterations) j["iterations"] = *c.iterations;
  return j.dump(2) + "\n";
}

CalibResult from_calib_json(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(source + ": not JSON: " + e.what());
  }
  if (!j.is_object()) throw InputError(source + ": not a JSON object");
  CalibResult out;
  const auto K = matrix<3, 3>(j, "K_thermal", source);
  const Pinhole pin = Pinhole::from_K(K, source + ": key \"K_thermal\"");
  out.params.fx = pin.fx;
  out.params.fy = pin.fy;
  out.params.cx = pin.cx;
  out.params.cy = pin.cy;
  const json& d = key(j, "dist_thermal", source);
  if (!d.is_array() || d.size() != 4)
    throw InputError(source + ": key \"dist_thermal\" must be [k1, k2, p1, p2]");
  for (int i = 0; i < 4; ++i) {
    if (!d[i].is_number()) throw InputError(source + ": key \"dist_thermal\" must be [k1, k2, p1, p2]");
    out.params.dist[i] = d[i].get<double>();
  }
  const Mat4 M = matrix<4, 4>(j, "T_thermal_from_rgb", source);
  if (M[3][0] != 0 || M[3][1] != 0 || M[3][2] != 0 || M[3][3] != 1)
    throw InputError(source + ": key \"T_thermal_from_rgb\": last row must be [0, 0, 0, 1]");
  const Pose T = from_matrix(M);
  const glm::dmat3 E = glm::transpose(T.R) * T.R - glm::dmat3(1.0);
  double worst = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) worst = std::max(worst, std::abs(E[c][r]));
  if (!(worst < 1e-6) || !(glm::determinant(T.R) > 0))
    throw InputError(source + ": key \"T_thermal_from_rgb\": the 3x3 part is not a rotation");
  out.params.xi = log_se3(T);
  out.params.form = ExpForm::Full;
  if (j.contains("K_rgb")) out.K_rgb = Pinhole::from_K(matrix<3, 3>(j, "K_rgb", source), source + ": key \"K_rgb\"");
  if (auto it = j.find("baseline_m"); it != j.end() && it->is_number()) out.baseline_m = it->get<double>();
  if (auto it = j.find("final_loss"); it != j.end() && it->is_number()) out.final_loss = it->get<double>();
  if (auto it = j.find("iterations"); it != j.end() && it->is_number_integer()) out.iterations = it->get<long long>();
  return out;
}

void write_calib_json(const std::filesystem::path& path, const CalibResult& c) { io::write_atomic(path, to_calib_json(c)); }

CalibResult read_calib_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open (missing or unreadable)");
  std::stringstream s;
  s << in.rdbuf();
  return from_calib_json(s.str(), path.string());
}

}  // namespace heatnet::calib
