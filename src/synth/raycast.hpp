#pragma once
// A CPU ray caster over the world's primitives: per pixel the nearest surface, its depth
// (z in the camera frame), normal and local coordinates. Tiles of pixels keep lists of the
// primitives whose projected bounds touch them, so each ray tests only a few primitives.
#include <vector>

#include "heatnet/synth/rig.hpp"
#include "synth/world.hpp"

namespace heatnet::synth {

inline constexpr int kSky = -1, kGround = -2;

struct View {
  const Camera* cam = nullptr;
  glm::dvec3 pos{0};    // camera centre in the world
  glm::dmat3 R_wc{1};   // camera -> world rotation
  const std::vector<glm::vec2>* rays = nullptr;  // per pixel: undistorted normalised (x, y)
};

// Normalised ray for every pixel of `cam` (undistorted through its model).
std::vector<glm::vec2> ray_table(const Camera& cam);

struct Surface {
  float depth = 0;       // camera z, 0 for sky
  int32_t prim = kSky;   // index into the frame's primitives, kSky or kGround
  glm::vec3 world{0};    // hit point
  glm::vec3 local{0};    // hit point in the primitive's frame (ground: world)
  glm::vec3 normal{0};   // world normal, facing the camera
};

// The primitives as they are at time t (moving ones advanced), culled to the camera's reach.
std::vector<Prim> prims_at(const Drive& d, double t, double z_cam);

void raycast(const View& view, const std::vector<Prim>& prims, std::vector<Surface>& out);

}  // namespace heatnet::synth
