#pragma once
// The synthetic rig: a rectified RGB stereo pair and a thermal camera with its own pose,
// intrinsics and radial-tangential distortion (OpenCV / Kalibr "radtan": k1 k2 p1 p2).
// Frames follow OpenCV: x right, y down, z forward. Depth is z in the left RGB frame.
#include <array>
#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace heatnet::synth {

struct Camera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 4> dist{0, 0, 0, 0};  // k1 k2 p1 p2

  // Normalised (undistorted) image coordinates -> pixel, with distortion.
  glm::dvec2 project_normalised(glm::dvec2 xn) const;
  // Pixel -> normalised undistorted coordinates (Newton iterations on the distortion model).
  glm::dvec2 unproject(glm::dvec2 pixel) const;
  // Same intrinsics for an image scaled by s (pixel centres stay on pixel centres).
  Camera scaled(double s) const;
};

// X_b = R X_a + t.
struct Pose {
  glm::dmat3 R{1.0};
  glm::dvec3 t{0.0};
  glm::dvec3 apply(glm::dvec3 x) const { return R * x + t; }
  Pose inverse() const;
  Pose operator*(const Pose& o) const;  // this after o
};

struct Rig {
  Camera left, right, thermal;
  Pose right_from_left;    // rectified: R = I, t = (-baseline, 0, 0)
  Pose thermal_from_left;  // a few cm and degrees
  double baseline() const { return -right_from_left.t.x; }
};

// The authors' rig (REFERENCE.md) scaled by `scale` (1 = 1920x650 RGB, 640x512 thermal), with
// the thermal rotation jittered slightly by `seed` so calibration code cannot hard-code it.
Rig make_rig(double scale, uint64_t seed);

// Writes calibration.json (all three cameras, both poses) and a Kalibr-style camchain YAML
// (cam0 = fl_rgb, cam1 = fl_ir, cam2 = fr_rgb; T_cn_cnm1 chains each camera to the previous).
void write_rig_json(const std::filesystem::path& path, const Rig& rig);
void write_camchain_yaml(const std::filesystem::path& path, const Rig& rig);
Rig read_rig_json(const std::filesystem::path& path);

// The raw thermal image warped into the left RGB frame with the rig's calibration and the
// left depth (metres, 0 = no return: treated as infinitely far). Bilinear; 0 = no coverage.
// `raw` is thermal.width x thermal.height, `depth` is left.width x left.height.
std::vector<uint16_t> warp_thermal_to_left(const Rig& rig, const std::vector<uint16_t>& raw,
                                           const std::vector<float>& depth);
// The thermal pixel seen by left pixel (x, y) at depth d; false if behind the thermal camera.
bool left_to_thermal_pixel(const Rig& rig, double x, double y, double d, glm::dvec2& out);

}  // namespace heatnet::synth
