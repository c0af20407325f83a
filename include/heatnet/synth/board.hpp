#pragma once
// A warm circle board for the target-based calibration baseline (the paper compares with
// Kalibr on a heated board): OpenCV's asymmetric circle grid on a flat board, shown in random
// poses in front of the synthetic rig and rendered analytically (ray-plane intersection,
// supersampled) in the left and right RGB (dark circles on a light board) and the thermal
// camera (warm circles on a cooler board, raw counts as fl_ir) through each camera's true
// pose, intrinsics and distortion.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/synth/rig.hpp"

namespace heatnet::synth {

// OpenCV's asymmetric grid: circle (row i, column j) is at ((2 j + i % 2) s, i s, 0) on the
// board (metres, board frame: x along a row, y down the rows, z into the board), the order
// cv::findCirclesGrid(CALIB_CB_ASYMMETRIC_GRID) returns for patternSize (cols, rows).
struct BoardSpec {
  int cols = 4, rows = 11;
  double spacing = 0.1;   // s: a 0.94 x 1.24 m board for 4x11, seen from 1.6-2.6 m
  double diameter = 0.0;  // circle diameter; 0 = 0.8 s (diagonal neighbours are 1.41 s apart)
  double margin = 0.0;    // board border beyond the outer circle centres; 0 = 1.2 s
  double diam() const { return diameter > 0 ? diameter : 0.8 * spacing; }
  double border() const { return margin > 0 ? margin : 1.2 * spacing; }
  std::vector<glm::dvec3> object_points() const;  // row-major, rows x cols
};

// "COLSxROWS" -> cols, rows (UsageError otherwise).
void parse_grid(const std::string& text, int& cols, int& rows);

// Which cameras a pose is meant for: both RGB and the thermal camera, or the thermal camera
// alone near its image corners (where its distortion is strongest and the narrow RGB view
// cannot follow).
enum class BoardView { Both, ThermalOnly };

struct BoardPose {
  Pose cam_from_board;  // into the left RGB frame
  BoardView view = BoardView::Both;
};

// `count` poses, deterministic in `seed`: about three quarters Both (the whole board inside
// the left RGB and the thermal image with a margin, filling 55-90% of the RGB height, tilted up
// to 35 degrees, some near the borders) and the rest ThermalOnly.
std::vector<BoardPose> board_poses(const Rig& rig, const BoardSpec& spec, int count, uint64_t seed);

// The circle centres projected (with distortion) into a camera whose frame is `cam_from_left`
// of the left RGB frame; false for a point behind the camera.
std::vector<glm::dvec2> project_board(const Camera& cam, const Pose& cam_from_left, const BoardSpec& spec,
                                      const Pose& left_from_board, bool* all_in_front = nullptr);

struct BoardImages {
  std::vector<uint8_t> left, right;  // 8-bit RGB, interleaved
  std::vector<uint16_t> thermal;     // raw counts (22300 + 40 x degrees C)
};
// Renders poses with `supersample`^2 samples a pixel (box filter: exact pixel-area coverage),
// then synth's thermal optics blur, column pattern (fixed by `sensor_seed`) and noise, and a
// mild RGB blur and noise; `noise_seed` seeds one image's noise.
class BoardRenderer {
 public:
  BoardRenderer(const Rig& rig, const BoardSpec& spec, int supersample, uint64_t sensor_seed);
  BoardImages render(const Pose& left_from_board, uint64_t noise_seed) const;

 private:
  Rig rig_;
  BoardSpec spec_;
  int k_;
  uint64_t sensor_seed_;
  std::vector<glm::dvec2> left_rays_, thermal_rays_;  // per fine sample, undistorted normalised
};

struct BoardSetOptions {
  std::filesystem::path out;
  std::string preset = "small";  // the rig of `heatnet synth --preset P --seed S`
  std::filesystem::path world;   // or the rig in WORLD/calibration.json (overrides preset)
  uint64_t seed = 1;
  int boards = 24;
  BoardSpec spec;
  int supersample = 4;
  int threads = 0;
};
struct BoardSetStats {
  int both = 0, thermal_only = 0;
  double spacing = 0, seconds = 0;
};
// Writes OUT/fl_rgb, fr_rgb, fl_ir (matched by stem board_NNN), rig.json (the calibrators'
// RIG.json: K_rgb, baseline_m, thermal width/height, focal_mm + pixel_pitch_mm), calibration.json
// and camchain.yaml (the truth, as synth writes them) and board.json (grid, spacing, poses).
BoardSetStats run_synth_board(const BoardSetOptions& options);

}  // namespace heatnet::synth
