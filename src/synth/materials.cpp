#include "synth/materials.hpp"

#include <cmath>

#include "synth/random.hpp"
#include "synth/vistas_ids.hpp"

namespace heatnet::synth {

namespace {
float wrap(float x, float period) { return x - period * std::floor(x / period); }
}  // namespace

Ground ground_at(const Drive& d, glm::vec3 w) {
  const Segment& s = segment_at(d, w.z);
  float ax = std::abs(w.x), rh = s.road_half;
  if (ax > rh) return Ground::Terrain;
  if (s.crosswalk && std::abs(w.z - s.crosswalk_z) < 2.0f) return wrap(w.x, 1.0f) < 0.5f ? Ground::Zebra : Ground::Road;
  if (ax < 0.07f && wrap(w.z, 9.0f) < 3.0f) return Ground::Marking;
  bool urban_side = s.urban[w.x > 0 ? 1 : 0];
  if (urban_side) {
    if (std::abs(ax - (rh - 2.2f)) < 0.06f) return Ground::Marking;
    if (ax > rh - 2.2f) return Ground::Parking;
  } else if (ax > rh - 0.35f && ax < rh - 0.22f) {
    return Ground::Marking;
  }
  // A manhole cover in the middle of a lane every ~23 m.
  float cell = std::floor(w.z / 23.0f), zc = cell * 23.0f + 11.5f;
  float xc = hash01(int64_t(cell), 7, d.seed) < 0.5f ? -1.75f : 1.75f;
  if (hash01(int64_t(cell), 9, d.seed) < 0.5f && glm::length(glm::vec2(w.x - xc, w.z - zc)) < 0.35f) return Ground::Manhole;
  return Ground::Road;
}

uint8_t ground_vistas(Ground g) {
  switch (g) {
    case Ground::Road: return vid::kRoad;
    case Ground::Marking: return vid::kMarking;
    case Ground::Zebra: return vid::kZebra;
    case Ground::Parking: return vid::kParking;
    case Ground::Manhole: return vid::kManhole;
    case Ground::Terrain: return vid::kTerrain;
  }
  return vid::kUnlabeled;
}

static Look ground_look(const Drive& d, glm::vec3 w) {
  Look l;
  Ground g = ground_at(d, w);
  float n = fbm(w.x * 1.7f, w.z * 1.7f, d.seed + 11), fine = hash01(int64_t(w.x * 40), int64_t(w.z * 40), d.seed);
  switch (g) {
    case Ground::Road:
    case Ground::Parking: {
      float patch = value_noise(w.x * 0.15f, w.z * 0.15f, d.seed + 3);
      l.albedo = glm::vec3(0.16f + 0.08f * patch + 0.05f * n + 0.03f * fine) * glm::vec3(1, 1, 1.03f);
      if (g == Ground::Parking) l.albedo *= 1.15f;
      l.delta_t = 1.0f * n;
      break;
    }
    case Ground::Marking:
    case Ground::Zebra:
      l.albedo = glm::vec3(0.75f + 0.1f * n);
      l.delta_t = -1.5f;  // paint: lower emissivity, reads colder
      break;
    case Ground::Manhole:
      l.albedo = glm::vec3(0.12f) + 0.05f * fine;
      l.delta_t = 3.0f;  // warm sewer air
      break;
    case Ground::Terrain: {
      float dry = value_noise(w.x * 0.08f, w.z * 0.08f, d.seed + 5);
      l.albedo = glm::mix(glm::vec3(0.16f, 0.3f, 0.08f), glm::vec3(0.36f, 0.3f, 0.16f), dry) * (0.7f + 0.5f * n + 0.2f * fine);
      l.delta_t = 2.0f * (n - 0.5f) + 1.5f * dry;
      break;
    }
  }
  return l;
}

Look look_at(const Drive& d, const std::vector<Prim>& prims, const Surface& s) {
  if (s.prim == kGround) return ground_look(d, s.world);
  Look l;
  if (s.prim < 0) return l;
  const Prim& p = prims[size_t(s.prim)];
  glm::vec3 q = s.local;
  uint64_t seed = mix(d.seed, p.id);
  float n = fbm(q.x * 3 + q.z * 3, q.y * 3, seed);
  l.albedo = p.color * (0.85f + 0.3f * n);
  switch (p.tex) {
    case Tex::Plain:
    case Tex::Grass:
    case Tex::Metal:
    case Tex::Cloth:
    case Tex::Skin:
      break;
    case Tex::Bark:
      l.albedo = p.color * (0.6f + 0.8f * fbm(q.x * 20, q.y * 4, seed));
      break;
    case Tex::Foliage: {
      float leaves = fbm(s.world.x * 4 + s.world.z * 2, s.world.y * 4, seed), spot = hash01(int64_t(s.world.x * 25), int64_t(s.world.y * 25 + s.world.z * 25), seed);
      l.albedo = p.color * (0.45f + 0.9f * leaves + 0.25f * spot);
      l.delta_t = 1.5f * (leaves - 0.5f);
      break;
    }
    case Tex::Tiles: {
      bool joint = wrap(q.x, 0.4f) < 0.02f || wrap(q.z, 0.4f) < 0.02f;
      l.albedo = p.color * (joint ? 0.7f : 0.9f + 0.2f * n);
      break;
    }
    case Tex::Facade: {
      // Local face coordinates: u along the wall, v height above the base.
      glm::vec3 ln = glm::vec3(std::abs(q.x) > p.h.x - 1e-3f, std::abs(q.y) > p.h.y - 1e-3f, std::abs(q.z) > p.h.z - 1e-3f);
      if (ln.y > 0) break;  // roof
      float u = ln.x > 0 ? q.z : q.x, v = q.y + p.h.y;
      float cw = 2.4f + 1.2f * hash01(int64_t(p.id), 1, d.seed), fh = 3.0f + 0.6f * hash01(int64_t(p.id), 2, d.seed);
      float fu = wrap(u, cw) / cw, fv = wrap(v, fh) / fh;
      float brick = hash01(int64_t(std::floor(u / 0.25f + (int(v / 0.08f) % 2) * 0.5f)), int64_t(v / 0.08f), seed);
      l.albedo = p.color * (0.8f + 0.15f * n + 0.1f * brick);
      if (v > 0.6f && fu > 0.22f && fu < 0.78f && fv > 0.28f && fv < 0.82f) {
        l.glass = true;
        l.albedo = glm::vec3(0.06f, 0.07f, 0.09f);
        l.delta_t = -2.5f;
        int64_t wu = int64_t(std::floor(u / cw)), wv = int64_t(std::floor(v / fh));
        if (hash01(wu + 1000 * int64_t(p.id), wv, d.seed + 77) < p.hot) {  // lit at night
          l.emission = glm::vec3(1.0f, 0.78f, 0.45f) * (0.35f + 0.4f * hash01(wu, wv, seed));
          if (d.night) l.delta_t = 1.0f;  // a lit room behind the cold glass
        }
      } else if (std::abs(fv - 0.1f) < 0.04f && v > fh) {
        l.albedo *= 0.7f;  // a ledge between floors
      }
      break;
    }
    case Tex::CarBody: {
      // Local +z is the front. Engine heat in the front third; lights on both ends.
      float front = q.z / p.h.z;
      if (p.hot > 0 && front > 0.35f) l.delta_t = p.hot * (front - 0.35f) / 0.65f + 4;
      if (p.hot > 0 && front < -0.9f && q.y < -p.h.y * 0.4f) l.delta_t = 12;  // exhaust
      bool side_light = std::abs(q.x) > p.h.x - 0.45f && std::abs(q.x) < p.h.x - 0.08f && std::abs(q.y) < 0.12f;
      if (front > 0.995f && side_light) {
        l.albedo = glm::vec3(0.9f);
        if (p.headlights) l.emission = glm::vec3(6.0f, 5.8f, 5.0f);
      } else if (front < -0.995f && side_light) {
        l.albedo = glm::vec3(0.6f, 0.05f, 0.05f);
        if (p.headlights) l.emission = glm::vec3(1.2f, 0.05f, 0.03f);
      }
      break;
    }
    case Tex::Glass:
      l.glass = true;
      l.albedo = glm::vec3(0.05f, 0.06f, 0.08f);
      l.delta_t = -3.0f;
      break;
    case Tex::Lamp:
      if (p.lamp && s.normal.y < -0.5f) l.emission = glm::vec3(8.0f, 6.5f, 4.0f);
      if (!p.lamp && std::abs(s.normal.y) < 0.5f) {  // a traffic light: three dots, one lit
        float v = (q.y + p.h.y) / (2 * p.h.y);
        int which = int(hash01(int64_t(p.id), 3, d.seed) * 3);
        float cx = glm::length(glm::vec2(std::abs(s.normal.x) > 0.5f ? q.z : q.x, 0)), cv = wrap(v * 3, 1.0f) - 0.5f;
        if (cx < 0.1f && std::abs(cv) < 0.3f && int(v * 3) == which) {
          glm::vec3 c = which == 0 ? glm::vec3(0.1f, 1.0f, 0.3f) : which == 1 ? glm::vec3(1.0f, 0.7f, 0.0f) : glm::vec3(1.0f, 0.05f, 0.02f);
          l.albedo = c * 0.4f;
          l.emission = c * 3.0f;
        }
      }
      break;
    case Tex::Sign: {
      float fr = std::max(std::abs(q.x) / p.h.x, std::abs(q.y) / p.h.y);
      if (std::abs(s.normal.z) > 0.5f || std::abs(s.normal.x) > 0.5f) {
        l.albedo = fr > 0.8f ? glm::vec3(0.85f) : p.color;  // a white border, retro-reflective at night
        if (d.night) l.emission = l.albedo * 0.08f;
      }
      break;
    }
  }
  return l;
}

}  // namespace heatnet::synth
