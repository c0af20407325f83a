#pragma once
// RGB pixels whose surface the thermal camera does not see. The thermal camera sits beside
// the RGB one (6 cm on the Freiburg rig), so just beyond one side of every foreground object
// the RGB camera sees background that the thermal camera sees the object in front of; the
// loss would sample the object's temperature there and compare it with the background's RGB
// edges. The side is always the same (the baseline's), so these pixels pull the estimate one
// way. With 6 cm and objects at 5 m against 20 m, the band is about 1 thermal pixel wide:
// a large share of the pixels at the silhouettes where the edges are.
#include <cstdint>
#include <vector>

#include "heatnet/calib/camera_model.hpp"
#include "heatnet/calib/loss.hpp"

namespace heatnet::calib {

// 1 where the pixel has depth and an RGB pixel of a nearer surface lands closer to it in the
// thermal image than 3/4 of the spacing its own neighbours land at. "Nearer" allows for the
// pixel's own surface: a depth step of more than 3% plus four RGB pixels' worth of its
// smooth depth slope (the smaller of its one-sided differences, so a silhouette beside it
// does not count as slope). Pixels merely beside a silhouette, with no parallax, stay.
std::vector<uint8_t> occluded_pixels(const std::vector<float>& depth, int width, int height, const Pinhole& K_rgb,
                                     const ThermalParams& params, int thermal_width, int thermal_height);

// The pair without those pixels (depth and A set to 0 there), so the loss skips them.
LossPair without_occluded(const LossPair& pair, const Pinhole& K_rgb, const ThermalParams& params);

}  // namespace heatnet::calib
