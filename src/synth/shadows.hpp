#pragma once
// Sun shadows on the ground and on low horizontal surfaces (road, sidewalk tops): each
// primitive's bounds are projected along the sun onto y = 0 and kept as a convex polygon.
// Cheap (no shadow rays) and good enough to teach a network that shadows are not class edges.
#include <glm/glm.hpp>
#include <vector>

#include "synth/world.hpp"

namespace heatnet::synth {

class GroundShadows {
 public:
  GroundShadows(const std::vector<Prim>& prims, glm::vec3 sun_dir);
  bool shadowed(glm::vec3 world) const;

 private:
  struct Poly {
    std::vector<glm::vec2> hull;  // counter-clockwise (x, z)
    glm::vec2 lo, hi;
  };
  std::vector<Poly> polys_;
  std::vector<std::vector<int>> bins_;  // polygons by z bin
  float z0_ = 0;
  static constexpr float kBin = 4.0f;
};

}  // namespace heatnet::synth
