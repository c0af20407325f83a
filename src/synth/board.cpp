// The warm circle board (synth/board.hpp): poses, analytic projection and rendering.
#include "heatnet/synth/board.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "heatnet/error.hpp"
#include "synth/random.hpp"
#include "synth/shade.hpp"

namespace heatnet::synth {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

glm::dmat3 rot_x(double a) { return glm::dmat3(1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a)); }
glm::dmat3 rot_y(double a) { return glm::dmat3(std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a)); }
glm::dmat3 rot_z(double a) { return glm::dmat3(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1); }

// Board-frame extent of the circle centres: x in [0, xmax], y in [0, ymax].
double x_max(const BoardSpec& s) { return (2 * (s.cols - 1) + (s.rows > 1 ? 1 : 0)) * s.spacing; }
double y_max(const BoardSpec& s) { return (s.rows - 1) * s.spacing; }

// Points that must be inside an image for the whole grid to be seen: each circle's rim at
// four angles.
std::vector<glm::dvec3> rim_points(const BoardSpec& s) {
  std::vector<glm::dvec3> out;
  const double r = 0.5 * s.diam();
  for (const glm::dvec3& c : s.object_points())
    for (int k = 0; k < 4; ++k) out.push_back(c + glm::dvec3(r * std::cos(k * 90 * kDeg), r * std::sin(k * 90 * kDeg), 0));
  return out;
}

bool inside(const Camera& cam, const Pose& cam_from_left, const Pose& left_from_board, const std::vector<glm::dvec3>& pts,
            double margin) {
  const Pose T = cam_from_left * left_from_board;
  for (const glm::dvec3& p : pts) {
    const glm::dvec3 X = T.apply(p);
    if (X.z < 0.2) return false;
    const glm::dvec2 q = cam.project_normalised({X.x / X.z, X.y / X.z});
    if (!(q.x >= margin && q.y >= margin && q.x <= cam.width - 1 - margin && q.y <= cam.height - 1 - margin)) return false;
  }
  return true;
}

// Per fine sample (supersample^2 a pixel): the undistorted normalised ray; empty for a camera
// without distortion (its rays are computed on the fly: a full-size RGB table is 320 MB).
std::vector<glm::dvec2> fine_rays(const Camera& cam, int k) {
  if (cam.dist == std::array<double, 4>{0, 0, 0, 0}) return {};
  const Camera fine = cam.scaled(k);
  std::vector<glm::dvec2> rays(size_t(fine.width) * fine.height);
  for (int y = 0; y < fine.height; ++y)
    for (int x = 0; x < fine.width; ++x) rays[size_t(y) * fine.width + x] = fine.unproject({double(x), double(y)});
  return rays;
}

// What a ray sees: 0 = background, 1 = board, 2 = circle.
int hit(const Pose& cam_from_board, const BoardSpec& s, glm::dvec2 xn) {
  const glm::dvec3 d(xn, 1.0), n = cam_from_board.R[2], t = cam_from_board.t;
  const double den = glm::dot(n, d);
  if (std::abs(den) < 1e-12) return 0;
  const double lambda = glm::dot(n, t) / den;
  if (lambda <= 0) return 0;
  const glm::dvec3 p = glm::transpose(cam_from_board.R) * (lambda * d - t);
  const double m = s.border();
  if (p.x < -m || p.y < -m || p.x > x_max(s) + m || p.y > y_max(s) + m) return 0;
  const double r2 = 0.25 * s.diam() * s.diam();
  const int i0 = int(std::floor(p.y / s.spacing));
  for (int i = std::max(0, i0); i <= std::min(s.rows - 1, i0 + 1); ++i) {
    const int j = int(std::lround((p.x / s.spacing - (i % 2)) / 2));
    for (int jj = std::max(0, j - 1); jj <= std::min(s.cols - 1, j + 1); ++jj) {
      const double dx = p.x - (2 * jj + i % 2) * s.spacing, dy = p.y - i * s.spacing;
      if (dx * dx + dy * dy <= r2) return 2;
    }
  }
  return 1;
}

// Coverage-weighted values of one camera: per pixel the mean of the fine samples' values.
std::vector<float> render_camera(const Camera& cam, const std::vector<glm::dvec2>& rays, int k, const Pose& cam_from_board,
                                 const BoardSpec& s, const float value[3], float bg_slope) {
  const int W = cam.width, H = cam.height, FW = W * k;
  const Camera fine = cam.scaled(k);
  std::vector<float> out(size_t(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      double sum = 0;
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
          const int fx = x * k + i, fy = y * k + j;
          const glm::dvec2 xn = rays.empty() ? glm::dvec2((fx - fine.cx) / fine.fx, (fy - fine.cy) / fine.fy)
                                             : rays[size_t(fy) * FW + size_t(fx)];
          const int c = hit(cam_from_board, s, xn);
          sum += c == 0 ? value[0] + bg_slope * (double(y) / H - 0.5) : value[c];
        }
      out[size_t(y) * W + x] = float(sum / (k * k));
    }
  return out;
}

}  // namespace

std::vector<glm::dvec3> BoardSpec::object_points() const {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) p.emplace_back((2 * j + i % 2) * spacing, i * spacing, 0.0);
  return p;
}

void parse_grid(const std::string& text, int& cols, int& rows) {
  const size_t x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t a = 0, b = 0;
    cols = std::stoi(text.substr(0, x), &a);
    rows = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1 || cols < 2 || rows < 3) throw std::invalid_argument("range");
  } catch (const std::exception&) {
    throw UsageError("--grid '" + text + "': expected COLSxROWS with COLS >= 2, ROWS >= 3 (e.g. 4x11)");
  }
}

std::vector<glm::dvec2> project_board(const Camera& cam, const Pose& cam_from_left, const BoardSpec& spec,
                                      const Pose& left_from_board, bool* all_in_front) {
  const Pose T = cam_from_left * left_from_board;
  std::vector<glm::dvec2> out;
  if (all_in_front) *all_in_front = true;
  for (const glm::dvec3& p : spec.object_points()) {
    const glm::dvec3 X = T.apply(p);
    if (X.z <= 1e-6 && all_in_front) *all_in_front = false;
    out.push_back(cam.project_normalised({X.x / X.z, X.y / X.z}));
  }
  return out;
}

std::vector<BoardPose> board_poses(const Rig& rig, const BoardSpec& spec, int count, uint64_t seed) {
  const std::vector<glm::dvec3> rim = rim_points(spec);
  const glm::dvec3 centre(0.5 * x_max(spec), 0.5 * y_max(spec), 0);
  // The board's short side (across the rows' direction, landscape) against the RGB height.
  const double short_side = x_max(spec) + 2 * spec.border();
  const double rgb_vfov = rig.left.height / rig.left.fy;
  const Pose identity;
  std::vector<BoardPose> out;
  for (int n = 0; n < count; ++n) {
    Rng rng(mix(mix(seed, 0xb0a4d), uint64_t(n)));
    const bool thermal_only = n % 4 == 3;
    for (int attempt = 0; attempt < 20000; ++attempt) {
      const double fill = thermal_only ? rng.uniform(0.5, 0.75) : rng.uniform(0.55, 0.9);
      const double dist = short_side / (fill * rgb_vfov);
      // Landscape: the board's rows run across the image.
      const double roll = (90 + rng.uniform(-15, 15)) * kDeg;
      const double tilt_x = rng.uniform(-35, 35) * kDeg, tilt_y = rng.uniform(-35, 35) * kDeg;
      BoardPose bp;
      bp.view = thermal_only ? BoardView::ThermalOnly : BoardView::Both;
      glm::dvec2 ray;
      if (thermal_only) {
        // Aim at a point near one of the thermal image's corners or edges.
        const Camera& t = rig.thermal;
        const double u = rng.chance(0.5) ? rng.uniform(0.15, 0.3) : rng.uniform(0.7, 0.85);
        const double v = rng.chance(0.5) ? rng.uniform(0.2, 0.35) : rng.uniform(0.65, 0.8);
        const glm::dvec2 xt = t.unproject({u * t.width, v * t.height});
        const glm::dvec3 dir_left = glm::transpose(rig.thermal_from_left.R) * glm::dvec3(xt, 1.0);
        ray = {dir_left.x / dir_left.z, dir_left.y / dir_left.z};
      } else {
        const Camera& l = rig.left;
        ray = l.unproject({rng.uniform(0.1, 0.9) * l.width, rng.uniform(0.3, 0.7) * l.height});
      }
      bp.cam_from_board.R = rot_x(tilt_x) * rot_y(tilt_y) * rot_z(roll);
      bp.cam_from_board.t = glm::dvec3(ray, 1.0) * dist - bp.cam_from_board.R * centre;
      const bool in_thermal = inside(rig.thermal, rig.thermal_from_left, bp.cam_from_board, rim, 2.0);
      const bool in_left = inside(rig.left, identity, bp.cam_from_board, rim, 2.0);
      if (!in_thermal || in_left == thermal_only) continue;
      if (!thermal_only && !inside(rig.right, rig.right_from_left, bp.cam_from_board, rim, 2.0)) continue;
      out.push_back(bp);
      break;
    }
    if (out.size() != size_t(n + 1))
      throw InputError("synth-board: found no board pose " + std::to_string(n) + " inside the views (grid too large for this rig?)");
  }
  return out;
}

BoardRenderer::BoardRenderer(const Rig& rig, const BoardSpec& spec, int k, uint64_t sensor_seed)
    : rig_(rig), spec_(spec), k_(k), sensor_seed_(sensor_seed) {
  if (k < 1 || k > 16) throw UsageError("supersample must be 1..16");
  left_rays_ = fine_rays(rig.left, k);  // the right camera is the same rectified pinhole
  thermal_rays_ = fine_rays(rig.thermal, k);
}

BoardImages BoardRenderer::render(const Pose& left_from_board, uint64_t noise_seed) const {
  BoardImages im;
  // Linear RGB: background wall, light board, dark circles.
  const float rgb_values[3] = {0.42f, 0.86f, 0.10f};
  // Degrees C: cool wall, board a little above air, heated circles.
  const float temp_values[3] = {12.0f, 20.0f, 42.0f};
  auto rgb = [&](const Camera& cam, const Pose& cam_from_left, uint64_t seed) {
    std::vector<float> v = render_camera(cam, left_rays_, k_, cam_from_left * left_from_board, spec_, rgb_values, 0.1f);
    cv::Mat m(cam.height, cam.width, CV_32F, v.data()), b;
    cv::GaussianBlur(m, b, cv::Size(0, 0), 0.5);  // lens softness (symmetric: centres stay put)
    Rng rng(seed);
    std::vector<uint8_t> out(size_t(cam.width) * cam.height * 3);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x)
        for (int c = 0; c < 3; ++c) {
          const double tint = c == 0 ? 1.0 : c == 1 ? 0.98 : 0.94;
          const double g = b.at<float>(y, x) * tint * 255 + rng.normal() * 1.5;
          out[(size_t(y) * cam.width + x) * 3 + c] = uint8_t(std::clamp(std::lround(g), 0L, 255L));
        }
    return out;
  };
  im.left = rgb(rig_.left, Pose{}, mix(noise_seed, 1));
  im.right = rgb(rig_.right, rig_.right_from_left, mix(noise_seed, 2));
  const std::vector<float> temps =
      render_camera(rig_.thermal, thermal_rays_, k_, rig_.thermal_from_left * left_from_board, spec_, temp_values, 1.5f);
  im.thermal = thermal_counts(temps, rig_.thermal.width, rig_.thermal.height, sensor_seed_, mix(noise_seed, 3));
  return im;
}

}  // namespace heatnet::synth
