#pragma once
// Inputs of `heatnet calibrate` / `heatnet align`: the rig file and a drive folder in the
// Freiburg layout, frames matched by file stem, with depth from the RGB stereo pair
// (OpenCV's semi-global matcher) or from .npy files.
//
// A frame's key is its file stem less the folder's name and "_" (fl_rgb/fl_rgb_0001.png and
// fl_ir/fl_ir_0001.png share key 0001; a stem without the prefix is its own key).
// Depth files: depth/ or fl_depth/ (float32 metres, 0 or non-finite = none), H x W.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "heatnet/calib/camera_model.hpp"
#include "heatnet/calib/loss.hpp"

namespace heatnet::calib {

// RIG.json: {"K_rgb": 3x3, "baseline_m": b, "width": Wt, "height": Ht, and either
// "focal_mm" + "pixel_pitch_mm" or "K_thermal": 3x3, optionally "thermal_psf_px"}. A missing
// key: InputError naming it.
inline constexpr double kDefaultThermalPsf = 0;  // off: see calib/loss.hpp, blur_grey

struct RigFile {
  Pinhole K_rgb;
  double baseline_m = 0;
  int thermal_width = 0, thermal_height = 0;
  ThermalParams initial;
  // The thermal optics' blur, a Gaussian sigma in thermal pixels (optional key thermal_psf_px):
  // load_pairs blurs the RGB by it (scaled to RGB pixels by the focal ratio), calib/loss.hpp.
  double thermal_psf_px = kDefaultThermalPsf;
};
RigFile read_rig_file(const std::filesystem::path& path);

enum class DepthSource { Stereo, Files };

struct DriveFrame {
  std::string key;
  std::filesystem::path rgb_left, rgb_right, thermal, depth;  // right or depth empty when unused
};
// Every fl_rgb frame with its thermal and right (stereo) or depth (files) partner; a missing
// partner is an InputError naming the frame and the file expected.
std::vector<DriveFrame> list_drive(const std::filesystem::path& dir, DepthSource depth, bool need_thermal = true);

struct FrameData {
  int width = 0, height = 0;
  std::vector<float> grey;   // left RGB as grey in [0, 1]
  std::vector<float> depth;  // metres, 0 = none
  int thermal_width = 0, thermal_height = 0;
  std::vector<float> thermal;  // raw counts
};
// Loads one frame; checks the thermal size against the rig and that depth is not empty.
FrameData load_frame(const DriveFrame& f, const RigFile& rig, DepthSource depth, bool need_thermal = true);

// Depth (metres) of the left image from a rectified grey stereo pair (8-bit) with
// cv::StereoSGBM: depth = f baseline / disparity, 0 where the matcher found none.
std::vector<float> stereo_depth(const std::vector<uint8_t>& left, const std::vector<uint8_t>& right, int width,
                                int height, double focal_px, double baseline_m);
// Fills the holes of a depth map along its rows: a gap between two depths gets the farther
// of them (holes in stereo are mostly occluded background), a row's leading and trailing gaps
// its nearest depth; rows without any depth stay empty. load_pairs fills the depth of every
// pair (either source) for the loss, which needs depth on a pixel set that does not follow
// the RGB texture: on stereo's own pixels (which the matcher finds where the RGB is textured)
// even true depth gave the loss a local minimum near the initial guess, and filled
// true depth (sky between objects gets their depth, so the skyline's thermal edge is compared
// whole) calibrates closer than unfilled.
void fill_depth_rows(std::vector<float>& depth, int width, int height);

}  // namespace heatnet::calib

namespace heatnet::calib {

// The drives under `dirs`: each folder that has fl_rgb/ is a drive; one that has not is
// searched recursively (so a synth output's freiburg/train gives all its drives).
std::vector<std::filesystem::path> find_drives(const std::vector<std::filesystem::path>& dirs);

// Up to `max_pairs` frames of the drives under `dirs` (a seeded random choice when there are
// more), loaded, their depth filled (fill_depth_rows), the RGB blurred by rig.thermal_psf_px
// and prepared for the loss (focal ratio from rig.K_rgb and rig.initial).
// `keys` gets the chosen frames' keys (drive path / key).
std::vector<LossPair> load_pairs(const std::vector<std::filesystem::path>& dirs, const RigFile& rig, DepthSource depth, int max_pairs,
                                 uint64_t seed, std::vector<std::string>* keys = nullptr);

}  // namespace heatnet::calib
