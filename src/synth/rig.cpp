#include "heatnet/synth/rig.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "synth/random.hpp"

namespace heatnet::synth {

glm::dvec2 Camera::project_normalised(glm::dvec2 xn) const {
  const auto [k1, k2, p1, p2] = dist;
  double x = xn.x, y = xn.y, r2 = x * x + y * y;
  double radial = 1 + k1 * r2 + k2 * r2 * r2;
  double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {fx * xd + cx, fy * yd + cy};
}

glm::dvec2 Camera::unproject(glm::dvec2 pixel) const {
  glm::dvec2 target{(pixel.x - cx) / fx, (pixel.y - cy) / fy}, x = target;
  if (dist == std::array<double, 4>{0, 0, 0, 0}) return target;
  const auto [k1, k2, p1, p2] = dist;
  for (int it = 0; it < 20; ++it) {  // Newton on distort(x) = target
    double r2 = x.x * x.x + x.y * x.y, radial = 1 + k1 * r2 + k2 * r2 * r2;
    double dr = 2 * k1 + 4 * k2 * r2;  // d radial / d r2 * 2
    glm::dvec2 f{x.x * radial + 2 * p1 * x.x * x.y + p2 * (r2 + 2 * x.x * x.x) - target.x,
                 x.y * radial + p1 * (r2 + 2 * x.y * x.y) + 2 * p2 * x.x * x.y - target.y};
    double a = radial + x.x * dr * x.x + 2 * p1 * x.y + 6 * p2 * x.x;
    double b = x.x * dr * x.y + 2 * p1 * x.x + 2 * p2 * x.y;
    double c = x.y * dr * x.x + 2 * p1 * x.x + 2 * p2 * x.y;
    double d = radial + x.y * dr * x.y + 6 * p1 * x.y + 2 * p2 * x.x;
    double det = a * d - b * c;
    if (std::abs(det) < 1e-12) break;
    glm::dvec2 step{(d * f.x - b * f.y) / det, (-c * f.x + a * f.y) / det};
    x -= step;
    if (std::abs(step.x) + std::abs(step.y) < 1e-12) break;
  }
  return x;
}

Camera Camera::scaled(double s) const {
  Camera c = *this;
  c.width = static_cast<int>(std::lround(width * s));
  c.height = static_cast<int>(std::lround(height * s));
  c.fx = fx * s;
  c.fy = fy * s;
  c.cx = (cx + 0.5) * s - 0.5;
  c.cy = (cy + 0.5) * s - 0.5;
  return c;
}

Pose Pose::inverse() const {
  Pose p;
  p.R = glm::transpose(R);
  p.t = -(p.R * t);
  return p;
}

Pose Pose::operator*(const Pose& o) const {
  Pose p;
  p.R = R * o.R;
  p.t = R * o.t + t;
  return p;
}

static glm::dmat3 rotation_xyz(double rx, double ry, double rz) {
  double cx = std::cos(rx), sx = std::sin(rx), cy = std::cos(ry), sy = std::sin(ry), cz = std::cos(rz), sz = std::sin(rz);
  // glm is column-major: glm::dmat3(col0, col1, col2).
  glm::dmat3 X(1, 0, 0, 0, cx, sx, 0, -sx, cx), Y(cy, 0, -sy, 0, 1, 0, sy, 0, cy), Z(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
  return Z * Y * X;
}

Rig make_rig(double scale, uint64_t seed) {
  Rig rig;
  Camera rgb;
  rgb.width = 1920;
  rgb.height = 650;
  rgb.fx = 997.0;
  rgb.fy = 996.8;
  rgb.cx = 966.0;
  rgb.cy = 287.5;
  Camera ir;
  ir.width = 640;
  ir.height = 512;
  ir.fx = 508.45;
  ir.fy = 508.27;
  ir.cx = 313.48;
  ir.cy = 250.80;
  ir.dist = {-0.4330, 0.1871, 0.00196, 0.00035};
  rig.left = rgb.scaled(scale);
  rig.right = rig.left;
  ir = ir.scaled(scale);
  rig.thermal = ir;
  rig.right_from_left.t = {-0.50, 0, 0};
  Rng rng(mix(seed, 0x51a7e));
  constexpr double deg = 3.14159265358979323846 / 180;
  rig.thermal_from_left.R = rotation_xyz((1.2 + rng.uniform(-0.5, 0.5)) * deg, (-2.0 + rng.uniform(-0.5, 0.5)) * deg,
                                         (0.6 + rng.uniform(-0.3, 0.3)) * deg);
  rig.thermal_from_left.t = {-0.0615, 0.0010, 0.0137};
  return rig;
}

namespace {
nlohmann::json camera_json(const Camera& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy},
          {"distortion_model", "radtan"}, {"distortion", {c.dist[0], c.dist[1], c.dist[2], c.dist[3]}}};
}
nlohmann::json pose_json(const Pose& p) {
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) m.push_back({p.R[0][r], p.R[1][r], p.R[2][r], p.t[r]});
  m.push_back({0, 0, 0, 1});
  return m;
}
Camera camera_from(const nlohmann::json& j) {
  Camera c;
  c.width = j.at("width");
  c.height = j.at("height");
  c.fx = j.at("fx");
  c.fy = j.at("fy");
  c.cx = j.at("cx");
  c.cy = j.at("cy");
  for (int i = 0; i < 4; ++i) c.dist[i] = j.at("distortion").at(i);
  return c;
}
Pose pose_from(const nlohmann::json& m) {
  Pose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R[c][r] = m.at(r).at(c);
    p.t[r] = m.at(r).at(3);
  }
  return p;
}
std::string matrix_yaml(const Pose& p, const char* indent) {
  std::ostringstream s;
  s.precision(12);
  for (int r = 0; r < 3; ++r) s << indent << "- [" << p.R[0][r] << ", " << p.R[1][r] << ", " << p.R[2][r] << ", " << p.t[r] << "]\n";
  s << indent << "- [0.0, 0.0, 0.0, 1.0]\n";
  return s.str();
}
std::string camera_yaml(const Camera& c, const char* topic, const char* overlaps) {
  std::ostringstream s;
  s.precision(12);
  s << "  cam_overlaps: " << overlaps << "\n  camera_model: pinhole\n  intrinsics: [" << c.fx << ", " << c.fy << ", " << c.cx << ", " << c.cy << "]\n"
    << "  distortion_model: radtan\n  distortion_coeffs: [" << c.dist[0] << ", " << c.dist[1] << ", " << c.dist[2] << ", "
    << c.dist[3] << "]\n  resolution: [" << c.width << ", " << c.height << "]\n  rostopic: " << topic << "\n";
  return s.str();
}
}  // namespace

void write_rig_json(const std::filesystem::path& path, const Rig& rig) {
  nlohmann::json j = {
      {"frames", "OpenCV: x right, y down, z forward; T_b_a maps points from frame a to frame b"},
      {"fl_rgb", camera_json(rig.left)},
      {"fr_rgb", camera_json(rig.right)},
      {"fl_ir", camera_json(rig.thermal)},
      {"T_fr_rgb_fl_rgb", pose_json(rig.right_from_left)},
      {"T_fl_ir_fl_rgb", pose_json(rig.thermal_from_left)},
      {"baseline_m", rig.baseline()},
  };
  io::write_atomic(path, j.dump(2) + "\n");
}

void write_camchain_yaml(const std::filesystem::path& path, const Rig& rig) {
  Pose ir_from_left = rig.thermal_from_left;
  Pose right_from_ir = rig.right_from_left * ir_from_left.inverse();
  std::string y = "cam0:\n" + camera_yaml(rig.left, "/camera/fl_rgb/image_rect", "[1, 2]") + "cam1:\n  T_cn_cnm1:\n" +
                  matrix_yaml(ir_from_left, "  ") + camera_yaml(rig.thermal, "/camera/fl_ir/image_raw", "[0, 2]") +
                  "cam2:\n  T_cn_cnm1:\n" + matrix_yaml(right_from_ir, "  ") +
                  camera_yaml(rig.right, "/camera/fr_rgb/image_rect", "[0, 1]");
  io::write_atomic(path, y);
}

Rig read_rig_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open (missing or unreadable)");
  try {
    auto j = nlohmann::json::parse(in);
    Rig rig;
    rig.left = camera_from(j.at("fl_rgb"));
    rig.right = camera_from(j.at("fr_rgb"));
    rig.thermal = camera_from(j.at("fl_ir"));
    rig.right_from_left = pose_from(j.at("T_fr_rgb_fl_rgb"));
    rig.thermal_from_left = pose_from(j.at("T_fl_ir_fl_rgb"));
    return rig;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": not a heatnet calibration file: " + e.what());
  }
}

bool left_to_thermal_pixel(const Rig& rig, double x, double y, double d, glm::dvec2& out) {
  glm::dvec3 ray{(x - rig.left.cx) / rig.left.fx, (y - rig.left.cy) / rig.left.fy, 1.0};
  // No return (sky): a point at infinity moves only with the rotation.
  glm::dvec3 xt = d > 0 ? rig.thermal_from_left.apply(ray * d) : rig.thermal_from_left.R * ray;
  if (xt.z <= 1e-6) return false;
  out = rig.thermal.project_normalised({xt.x / xt.z, xt.y / xt.z});
  return true;
}

std::vector<uint16_t> warp_thermal_to_left(const Rig& rig, const std::vector<uint16_t>& raw, const std::vector<float>& depth) {
  const int W = rig.left.width, H = rig.left.height, tw = rig.thermal.width, th = rig.thermal.height;
  std::vector<uint16_t> out(size_t(W) * H, 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      glm::dvec2 p;
      if (!left_to_thermal_pixel(rig, x, y, depth[size_t(y) * W + x], p)) continue;
      if (!(p.x >= 0 && p.y >= 0 && p.x <= tw - 1 && p.y <= th - 1)) continue;
      int x0 = std::min(int(p.x), tw - 2), y0 = std::min(int(p.y), th - 2);
      double fx = p.x - x0, fy = p.y - y0;
      auto at = [&](int xx, int yy) { return double(raw[size_t(yy) * tw + xx]); };
      double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
      out[size_t(y) * W + x] = static_cast<uint16_t>(std::clamp(std::lround(v), 1l, 65535l));
    }
  return out;
}

}  // namespace heatnet::synth
