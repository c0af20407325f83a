#pragma once
// What the calibration produces besides CALIB.json: the thermal image warped into the left
// RGB frame (`fl_ir_aligned`), a Kalibr-style camchain YAML, and pictures (loss curve, edge
// overlays).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "heatnet/calib/camera_model.hpp"
#include "heatnet/calib/loss.hpp"

namespace heatnet::calib {

// Raw thermal (Wt x Ht) warped into the W x H left RGB frame: bilinear at the projection of
// each pixel at its depth (depth 0 = no return: infinitely far, as synth does); 0 where the
// projection falls outside the thermal image or behind it.
std::vector<uint16_t> align_thermal(const std::vector<uint16_t>& raw, int Wt, int Ht, const std::vector<float>& depth,
                                    int W, int H, const ThermalParams& params, const Pinhole& K_rgb);

// cam0 = left RGB (pinhole, no distortion), cam1 = thermal (radtan) with T_cn_cnm1 =
// T_thermal_from_rgb; written atomically.
void write_camchain(const std::filesystem::path& path, const ThermalParams& p, const Pinhole& K_rgb, int W, int H,
                    int Wt, int Ht);

// An RGB picture: the pair's grey RGB, with the thermal edges warped by `params` in red.
void write_edge_overlay(const std::filesystem::path& path, const LossPair& pair, const ThermalParams& params,
                        const Pinhole& K_rgb);
// Loss per iteration (log scale) as a 640x360 PNG.
void write_loss_plot(const std::filesystem::path& path, const std::vector<double>& loss);

}  // namespace heatnet::calib
