#pragma once
// What a surface looks like: its Vistas label, albedo and emission at a hit point. Kept apart
// from the lighting so labels, RGB and thermal all agree on the same surface description.
#include <glm/glm.hpp>

#include "synth/raycast.hpp"

namespace heatnet::synth {

enum class Ground : uint8_t { Road, Marking, Zebra, Parking, Manhole, Terrain };
Ground ground_at(const Drive& d, glm::vec3 w);
uint8_t ground_vistas(Ground g);

struct Look {
  glm::vec3 albedo{0.5f};
  glm::vec3 emission{0};  // night only: lamps, lit windows, car lights
  float delta_t = 0;      // degrees C on top of the base temperature (texture, engine, windows)
  bool glass = false;     // reflects the sky (colder in thermal, sky tint in RGB)
};
Look look_at(const Drive& d, const std::vector<Prim>& prims, const Surface& s);

}  // namespace heatnet::synth
