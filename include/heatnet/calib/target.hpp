#pragma once
// The target-based baseline of issue 7 (the paper compares with Kalibr on a heated board):
// OpenCV's asymmetric circle-grid detection in the left RGB and the thermal images of a board
// folder, cv::calibrateCamera for the thermal intrinsics and distortion (k1 k2 p1 p2, k3 = 0),
// then cv::stereoCalibrate with both cameras' intrinsics fixed (the rectified RGB's K_rgb from
// RIG.json, no distortion) for T_thermal_from_rgb.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/calib/camera_model.hpp"
#include "heatnet/calib/drive.hpp"

namespace heatnet::calib {

// OpenCV's asymmetric grid of `cols` x `rows` circles, spacing s: circle (i, j) at
// ((2 j + i % 2) s, i s, 0), row-major (synth::BoardSpec draws the same).
struct CircleGrid {
  int cols = 4, rows = 11;
  double spacing = 0.1;
  double diameter = 0;  // of the circles; 0 = 0.8 spacing (synth's board)
  double diam() const { return diameter > 0 ? diameter : 0.8 * spacing; }
};

// Raw thermal counts to 8 bit over a robust range (the 1st to 99.5th percentile), inverted
// when `invert` (warm circles become dark blobs, what the blob detector looks for).
std::vector<uint8_t> thermal_to_8bit(const std::vector<uint16_t>& raw, bool invert = true);

// cv::findCirclesGrid(CALIB_CB_ASYMMETRIC_GRID) on dark circles in an 8-bit grey image, with a
// blob detector sized for small images (circles of a few pixels), then each centre refined to
// the grey-level centroid of its circle (the detector's centres come from thresholded contours,
// which quantise). False when the grid is not found.
bool find_circle_grid(const std::vector<uint8_t>& grey, int width, int height, const CircleGrid& grid,
                      std::vector<glm::dvec2>& centres, bool refine = true);

struct TargetRun {
  CalibResult calib;       // K_thermal, dist_thermal, T_thermal_from_rgb, K_rgb, baseline_m
  int width = 0, height = 0;  // RGB size
  int images = 0, found_rgb = 0, found_thermal = 0, found_both = 0;
  double rms_thermal_px = 0;  // cv::calibrateCamera's RMS reprojection error
  double rms_stereo_px = 0;   // cv::stereoCalibrate's (both cameras)
};

// The image of a circle is not centred on the image of its centre (perspective and
// distortion): where the centroid of the circle of `radius` about board point `centre` lands
// minus where the centre lands, for a board at (rvec, tvec) seen by (K, dist) (3x3 row-major,
// k1 k2 p1 p2).
glm::dvec2 circle_centroid_bias(glm::dvec3 centre, double radius, const std::array<double, 3>& rvec,
                                const std::array<double, 3>& tvec, const std::array<std::array<double, 3>, 3>& K,
                                const std::array<double, 4>& dist);

// DIR holds fl_rgb/ (RGB or grey PNGs, rectified) and fl_ir/ (16-bit raw) matched by file stem
// as in calib/drive.hpp. Every image is searched; thermal intrinsics come from every thermal
// detection, the pose from the frames found in both. The detected centres are corrected for
// circle_centroid_bias under the current estimate and both calibrations rerun (twice). InputError (naming the file or folder)
// for a missing folder, an unmatched stem, a thermal image of another size than the rig's, no
// board found in a camera, or fewer than 3 boards found in both.
TargetRun calibrate_target(const std::filesystem::path& dir, const RigFile& rig, const CircleGrid& grid);

// CALIB.json text: to_calib_json's keys plus "target" with the detection statistics.
std::string target_calib_json(const TargetRun& run, const CircleGrid& grid);

}  // namespace heatnet::calib
