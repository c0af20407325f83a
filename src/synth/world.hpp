#pragma once
// The synthetic street world: analytic primitives in a world frame (X right, Y up, Z along the
// road, metres), each with a Vistas label, an albedo texture and day/night temperatures.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace heatnet::synth {

enum class Shape : uint8_t { Box, Cylinder, Ellipsoid };
// How a surface is textured (colour and thermal detail).
enum class Tex : uint8_t { Plain, Facade, Foliage, Grass, Tiles, Metal, Cloth, Skin, CarBody, Glass, Lamp, Sign, Bark };
// Cut-outs: parts of a box that are not there (fence lattice, bicycle frame and wheels).
enum class Cut : uint8_t { None, Lattice, Bicycle, Rail };

struct Prim {
  Shape shape = Shape::Box;
  Tex tex = Tex::Plain;
  Cut cut = Cut::None;
  uint8_t vistas = 0;
  glm::vec3 c{0};  // box/ellipsoid centre; cylinder base centre
  glm::vec3 h{1};  // half extents / radii; cylinder: (radius, height, radius)
  float yaw = 0;   // about +Y
  float cos_yaw = 1, sin_yaw = 0;  // cached by prims_at (the ray caster's inner loop needs them)
  glm::vec3 color{0.5f};
  glm::vec3 vel{0};       // m/s (people walking, cars driving)
  float temp_day = 20, temp_night = 10;  // degrees C
  float hot = 0;          // extra degrees at the front (running engine) / lit windows at night
  bool lamp = false;      // a street-lamp head: a light source at night
  bool headlights = false;  // a running car: headlights at its front face (-Z local side), at night
  uint32_t id = 0;        // texture seed
};

// Ground regions across the road (the ground plane y = 0 is analytic, not a primitive).
struct Segment {
  float z0 = 0, z1 = 0;
  bool urban[2] = {true, true};  // left (x < 0), right (x > 0) side
  float road_half = 3.5f;  // road from -road_half to +road_half
  bool crosswalk = false;
  float crosswalk_z = 0;
};

struct Drive {
  uint64_t seed = 0;
  bool night = false;
  std::vector<Prim> prims;
  std::vector<Segment> segments;
  glm::vec3 sun_dir{0.3f, 0.8f, 0.4f};  // towards the sun
  float overcast = 0;                   // 0 clear .. 1 grey sky, no direct sun
  float ambient_temp_day = 18, ambient_temp_night = 6;
  float cam_height = 1.7f, cam_x = 1.75f, pitch = 0, step = 2.0f;
};

// A street of `frames` camera steps, urban and rural segments, deterministic in `seed`.
// Every class appears within the first frames (the tests rely on it).
Drive generate_drive(uint64_t seed, bool night, int frames);

const Segment& segment_at(const Drive& d, float z);

}  // namespace heatnet::synth
