#pragma once
// Turning ray-cast surfaces into labels, day/night RGB and thermal raw counts.
#include <cstdint>
#include <vector>

#include "synth/raycast.hpp"

namespace heatnet::synth {

// Raw counts = kCountsAt0C + kCountsPerDegree * T: the scene's temperatures (about -12 C sky to
// 60 C engines) land inside the authors' clip range [21800, 25000].
inline constexpr double kCountsAt0C = 22300, kCountsPerDegree = 40;

// Vistas id of each pixel.
std::vector<uint8_t> vistas_labels(const Drive& d, const std::vector<Prim>& prims, const std::vector<Surface>& s);

// 8-bit RGB (interleaved). Night: little ambient light, street lamps, headlights with glare,
// lit windows, sensor noise and blur. `noise_seed` makes the sensor noise per frame.
std::vector<uint8_t> shade_rgb(const Drive& d, const std::vector<Prim>& prims, const View& view,
                               const std::vector<Surface>& s, uint64_t noise_seed);

// Temperature in degrees C of every pixel (material, sun load by day, engines, people).
std::vector<float> temperatures(const Drive& d, const std::vector<Prim>& prims, const View& view,
                                const std::vector<Surface>& s);
// Raw 16-bit counts with optics blur, fixed-pattern column offsets (per drive) and noise.
std::vector<uint16_t> thermal_counts(const std::vector<float>& temps, int width, int height, uint64_t drive_seed,
                                     uint64_t noise_seed);

}  // namespace heatnet::synth
