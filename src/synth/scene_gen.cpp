// Procedural streets: urban sides (curb, sidewalk, facades, lamps, parked cars, pedestrians)
// and rural sides (terrain, fences, trees, hedges, utility poles), plus traffic in both lanes.
#include <algorithm>
#include <cmath>

#include "synth/random.hpp"
#include "synth/vistas_ids.hpp"
#include "synth/world.hpp"

namespace heatnet::synth {

namespace {

constexpr float kPi = 3.14159265f;

glm::vec3 hsv(float h, float s, float v) {
  h = h - std::floor(h);
  float r = std::clamp(std::abs(h * 6 - 3) - 1, 0.f, 1.f), g = std::clamp(2 - std::abs(h * 6 - 2), 0.f, 1.f),
        b = std::clamp(2 - std::abs(h * 6 - 4), 0.f, 1.f);
  return v * glm::mix(glm::vec3(1), glm::vec3(r, g, b), s);
}

struct Builder {
  Drive& d;
  Rng& rng;
  uint32_t next_id = 1;

  // The returned reference is valid until the next add (the vector may grow).
  Prim& add(Shape s, uint8_t vistas, Tex tex, glm::vec3 c, glm::vec3 h, glm::vec3 color, float t_day, float t_night) {
    Prim p;
    p.shape = s;
    p.vistas = vistas;
    p.tex = tex;
    p.c = c;
    p.h = h;
    p.color = color;
    p.temp_day = t_day;
    p.temp_night = t_night;
    p.id = next_id++;
    d.prims.push_back(p);
    return d.prims.back();
  }
  // A box standing on the ground (or on `base`), centre x/z given.
  Prim& box(uint8_t v, Tex t, float x, float base, float z, glm::vec3 size, glm::vec3 col, float td, float tn) {
    return add(Shape::Box, v, t, {x, base + size.y / 2, z}, size / 2.f, col, td, tn);
  }
  Prim& cyl(uint8_t v, Tex t, float x, float base, float z, float r, float height, glm::vec3 col, float td, float tn) {
    return add(Shape::Cylinder, v, t, {x, base, z}, {r, height, r}, col, td, tn);
  }

  float amb_d() const { return d.ambient_temp_day; }
  float amb_n() const { return d.ambient_temp_night; }

  void person(float x, float z, glm::vec3 vel, uint8_t v = vid::kPerson, float base = 0) {
    float s = float(rng.uniform(0.8, 1.1));
    if (rng.chance(0.1)) s = float(rng.uniform(0.55, 0.75));  // a child
    glm::vec3 top = hsv(float(rng.uniform()), float(rng.uniform(0.2, 0.9)), float(rng.uniform(0.15, 0.9)));
    glm::vec3 legs = hsv(float(rng.uniform(0.55, 0.7)), float(rng.uniform(0, 0.6)), float(rng.uniform(0.1, 0.5)));
    glm::vec3 skin = hsv(float(rng.uniform(0.03, 0.09)), float(rng.uniform(0.3, 0.6)), float(rng.uniform(0.35, 0.95)));
    // Clothes are a few degrees below skin; both are warm against the night.
    // Set each part's velocity right away: a later push_back may move the vector.
    box(v, Tex::Cloth, x, base, z, {0.34f * s, 0.86f * s, 0.22f * s}, legs, 29, 28).vel = vel;
    cyl(v, Tex::Cloth, x, base + 0.86f * s, z, 0.21f * s, 0.64f * s, top, 30, 29).vel = vel;
    add(Shape::Ellipsoid, v, Tex::Skin, {x, base + (1.50f + 0.13f) * s, z}, glm::vec3(0.1f, 0.13f, 0.11f) * s, skin, 34, 33.5f).vel = vel;
  }

  void car(float x, float z, bool oncoming, bool running, float speed) {
    bool big = rng.chance(0.12);
    uint8_t v = big ? (rng.chance(0.5) ? vid::kBus : vid::kTruck) : vid::kCar;
    float len = big ? float(rng.uniform(7, 11)) : float(rng.uniform(3.8, 4.8)), wid = big ? 2.5f : float(rng.uniform(1.7, 1.9));
    float body_h = big ? 2.6f : float(rng.uniform(0.7, 0.9)), cabin_h = big ? 0.0f : float(rng.uniform(0.45, 0.6));
    glm::vec3 col = rng.chance(0.3) ? glm::vec3(float(rng.uniform(0.05, 0.9))) : hsv(float(rng.uniform()), float(rng.uniform(0.4, 0.9)), float(rng.uniform(0.2, 0.85)));
    float yaw = oncoming ? kPi : 0;
    glm::vec3 vel{0, 0, oncoming ? -speed : speed};
    float td = running ? amb_d() + 12 : amb_d() + 3, tn = running ? amb_n() + 14 : amb_n() + 1;
    auto& body = box(v, Tex::CarBody, x, 0.3f, z, {wid, body_h, len}, col, td, tn);
    body.yaw = yaw;
    body.vel = vel;
    body.hot = running ? 25 : 0;
    body.headlights = running;
    if (cabin_h > 0) {
      auto& cab = box(v, Tex::Glass, x, 0.3f + body_h, z - (oncoming ? -0.3f : 0.3f), {wid - 0.15f, cabin_h, len * 0.5f}, col, td - 2, tn - 1);
      cab.yaw = yaw;
      cab.vel = vel;
    }
    for (int i = 0; i < 4; ++i) {  // wheels: warm when driving (tyres, brakes)
      float wx = x + (i % 2 ? 1 : -1) * (wid / 2 - 0.12f), wz = z + (i / 2 ? 1 : -1) * (len / 2 - 0.8f);
      auto& w = box(v, Tex::Plain, wx, 0, wz, {0.26f, 0.62f, 0.62f}, glm::vec3(0.04f), td + (running ? 8 : 0), tn + (running ? 10 : 0));
      w.vel = vel;
    }
  }

  void bicycle(float x, float z, float yaw, glm::vec3 vel, bool motor) {
    auto& b = box(motor ? vid::kMotorcycle : vid::kBicycle, Tex::Metal, x, 0, z, {0.08f, 1.0f, 1.75f},
                  hsv(float(rng.uniform()), 0.7f, float(rng.uniform(0.2, 0.8))), amb_d() + (motor ? 15 : 0), amb_n() + (motor ? 18 : 0));
    b.cut = Cut::Bicycle;
    b.yaw = yaw;
    b.vel = vel;
  }

  void tree(float x, float z) {
    float hgt = float(rng.uniform(4, 11)), r = float(rng.uniform(1.5, 3.5));
    cyl(vid::kVegetation, Tex::Bark, x, 0, z, float(rng.uniform(0.12, 0.3)), hgt - r, glm::vec3(0.25f, 0.18f, 0.12f), amb_d() - 1, amb_n() + 1);
    add(Shape::Ellipsoid, vid::kVegetation, Tex::Foliage, {x, hgt - r * 0.6f, z}, {r, r * float(rng.uniform(0.8, 1.3)), r},
        hsv(float(rng.uniform(0.2, 0.33)), float(rng.uniform(0.5, 0.8)), float(rng.uniform(0.25, 0.5))), amb_d() - 1, amb_n() + 0.5f);
  }

  void pole_with(float x, float z, int kind) {  // 0 sign, 1 traffic light, 2 street lamp
    float hgt = kind == 2 ? float(rng.uniform(5.5, 8)) : float(rng.uniform(2.6, 3.4));
    uint8_t v = kind == 2 ? vid::kStreetLight : vid::kPole;
    cyl(v, Tex::Metal, x, 0, z, 0.07f, hgt, glm::vec3(0.35f), amb_d() - 1, amb_n() - 1);
    float side = x > 0 ? -1.f : 1.f;
    if (kind == 0) {
      auto& s = box(vid::kSignFront, Tex::Sign, x, hgt - 0.7f, z - 0.05f, {0.65f, 0.65f, 0.04f},
                    rng.chance(0.5) ? glm::vec3(0.8f, 0.1f, 0.1f) : glm::vec3(0.1f, 0.25f, 0.75f), amb_d(), amb_n() - 1);
      s.yaw = float(rng.uniform(-0.3, 0.3));
    } else if (kind == 1) {
      box(vid::kTrafficLight, Tex::Lamp, x, hgt - 0.9f, z, {0.3f, 0.9f, 0.3f}, glm::vec3(0.1f), amb_d() + 3, amb_n() + 6).lamp = false;
    } else {
      box(v, Tex::Metal, x + side * 0.7f, hgt - 0.1f, z, {1.4f, 0.08f, 0.08f}, glm::vec3(0.35f), amb_d() - 1, amb_n() - 1);
      auto& head = box(v, Tex::Lamp, x + side * 1.3f, hgt - 0.25f, z, {0.5f, 0.18f, 0.3f}, glm::vec3(0.9f, 0.85f, 0.7f), amb_d() + 2, amb_n() + 25);
      head.lamp = true;
    }
  }

  void background_object(float x, float z) {
    int k = rng.integer(0, 5);
    glm::vec3 col = hsv(float(rng.uniform()), float(rng.uniform(0.2, 0.8)), float(rng.uniform(0.2, 0.7)));
    switch (k) {
      case 0: cyl(vid::kTrashCan, Tex::Metal, x, 0.12f, z, 0.3f, 1.0f, col, amb_d() + 1, amb_n()); break;
      case 1: box(vid::kBench, Tex::Plain, x, 0.12f, z, {0.6f, 0.5f, 1.8f}, glm::vec3(0.4f, 0.28f, 0.15f), amb_d(), amb_n() - 1); break;
      case 2: box(vid::kMailbox, Tex::Metal, x, 0.12f, z, {0.4f, 1.2f, 0.4f}, glm::vec3(0.85f, 0.7f, 0.05f), amb_d(), amb_n() - 1); break;
      case 3: box(vid::kJunctionBox, Tex::Metal, x, 0.12f, z, {0.5f, 1.3f, 0.9f}, glm::vec3(0.55f, 0.6f, 0.55f), amb_d() + 1, amb_n() + 3); break;
      case 4: cyl(vid::kHydrant, Tex::Metal, x, 0.12f, z, 0.13f, 0.7f, glm::vec3(0.8f, 0.1f, 0.1f), amb_d(), amb_n() - 1); break;
      default: {
        auto& b = box(vid::kBillboard, Tex::Sign, x, 0.12f, z, {0.15f, 2.4f, 1.4f}, col, amb_d() + 1, amb_n() + 2);
        b.yaw = float(rng.uniform(-0.4, 0.4));
      }
    }
  }

  void facade_row(float side, float x_near, float z0, float z1) {
    float z = z0;
    while (z < z1) {
      float w = float(rng.uniform(6, 20));
      if (rng.chance(0.12)) {  // an alley with a tree or a wall
        if (rng.chance(0.5)) tree(side * (x_near + 3), z + 2);
        else box(vid::kWall, Tex::Plain, side * (x_near + 0.3f), 0, z + 2, {0.3f, float(rng.uniform(1, 2.5)), 4}, glm::vec3(float(rng.uniform(0.4, 0.8))), amb_d() + 1, amb_n() + 2);
        z += 5;
        continue;
      }
      float hgt = float(rng.uniform(5, 22)), depth = 12, setback = float(rng.uniform(0, 2));
      glm::vec3 col = hsv(float(rng.uniform(0.0, 0.15)), float(rng.uniform(0.05, 0.5)), float(rng.uniform(0.35, 0.9)));
      auto& b = box(vid::kBuilding, Tex::Facade, side * (x_near + setback + depth / 2), 0, z + w / 2, {depth, hgt, w - 0.2f}, col, amb_d() + 2, amb_n() + 2.5f);
      b.hot = float(rng.uniform(0.2, 0.6));  // fraction of lit windows at night
      z += w;
    }
  }

  void urban_side(const Segment& s, float side, bool showcase) {
    float rh = s.road_half, sw = float(rng.uniform(2, 4));
    float len = s.z1 - s.z0, zc = (s.z0 + s.z1) / 2;
    float curb_h = float(rng.uniform(0.1, 0.15));
    box(vid::kCurb, Tex::Plain, side * (rh + 0.08f), 0, zc, {0.16f, curb_h, len}, glm::vec3(0.62f), amb_d() + 3, amb_n() + 2.5f);
    box(vid::kSidewalk, Tex::Tiles, side * (rh + 0.16f + sw / 2), 0, zc, {sw, curb_h - 0.01f, len},
        glm::vec3(float(rng.uniform(0.45, 0.7))) * glm::vec3(1, 0.97f, 0.93f), amb_d() + 4, amb_n() + 3.5f);
    facade_row(side, rh + 0.16f + sw, s.z0, s.z1);
    float lamp_gap = float(rng.uniform(18, 30));
    for (float z = s.z0 + float(rng.uniform(2, 10)); z < s.z1; z += lamp_gap) pole_with(side * (rh + 0.5f), z, 2);
    for (float z = s.z0 + float(rng.uniform(5, 25)); z < s.z1; z += float(rng.uniform(15, 40))) pole_with(side * (rh + 0.6f), z, rng.chance(0.25) ? 1 : 0);
    int people = rng.integer(0, 4) + (showcase ? 2 : 0);
    for (int i = 0; i < people; ++i) {
      float z = showcase && i < 2 ? float(rng.uniform(12, 22)) : float(rng.uniform(s.z0, s.z1));
      float walk = rng.chance(0.7) ? float(rng.uniform(0.8, 1.6)) * (rng.chance(0.5) ? 1 : -1) : 0;
      person(side * (rh + 0.16f + float(rng.uniform(0.4, sw - 0.4))), z, {0, 0, walk}, vid::kPerson, curb_h);
    }
    for (float z = s.z0 + float(rng.uniform(0, 8)); z < s.z1 - 4; z += float(rng.uniform(5.5, 14)))
      if (rng.chance(0.55) || (showcase && z < 30)) car(side * (rh - 1.1f), z, side < 0, false, 0);
    int objects = rng.integer(1, 4) + (showcase ? 1 : 0);
    for (int i = 0; i < objects; ++i) {
      float z = showcase && i == 0 ? float(rng.uniform(10, 20)) : float(rng.uniform(s.z0, s.z1));
      background_object(side * (rh + 0.16f + sw - 0.5f), z);
    }
    int bikes = rng.integer(0, 2) + (showcase ? 1 : 0);
    for (int i = 0; i < bikes; ++i) {
      float z = showcase && i == 0 ? float(rng.uniform(10, 16)) : float(rng.uniform(s.z0, s.z1));
      bicycle(side * (rh + 0.16f + sw - 1.2f), z, float(rng.uniform(0.5, 1.1)) * side, {0, 0, 0}, rng.chance(0.2));
    }
    if (rng.chance(0.4)) tree(side * (rh + 0.16f + sw * 0.6f), float(rng.uniform(s.z0, s.z1)));
  }

  void rural_side(const Segment& s, float side, bool showcase) {
    float rh = s.road_half;
    if (rng.chance(0.6) || showcase) {  // a fence along the field
      float fx = side * (rh + float(rng.uniform(1.0, 3.5))), h = float(rng.uniform(0.9, 1.8));
      auto& f = box(vid::kFence, Tex::Metal, fx, 0, (s.z0 + s.z1) / 2, {0.05f, h, s.z1 - s.z0}, glm::vec3(float(rng.uniform(0.3, 0.6))), amb_d() - 1, amb_n() - 1);
      f.cut = Cut::Lattice;
    } else if (rng.chance(0.5)) {
      auto& g = box(vid::kGuardRail, Tex::Metal, side * (rh + 0.6f), 0, (s.z0 + s.z1) / 2, {0.1f, 0.75f, s.z1 - s.z0}, glm::vec3(0.6f), amb_d() - 1, amb_n() - 1);
      g.cut = Cut::Rail;
    }
    int trees = rng.integer(2, 8) + (showcase ? 2 : 0);
    for (int i = 0; i < trees; ++i)
      tree(side * (rh + float(rng.uniform(4, 25))), showcase && i < 2 ? float(rng.uniform(14, 30)) : float(rng.uniform(s.z0, s.z1)));
    if (rng.chance(0.5))
      box(vid::kVegetation, Tex::Foliage, side * (rh + float(rng.uniform(2, 6))), 0, float(rng.uniform(s.z0, s.z1)),
          {1.2f, float(rng.uniform(0.8, 2.2)), float(rng.uniform(4, 15))}, hsv(0.27f, 0.6f, 0.3f), amb_d() - 1, amb_n() + 0.5f);
    if (rng.chance(0.7))  // a forest edge or a farm in the distance
      box(rng.chance(0.7) ? vid::kVegetation : vid::kBuilding, rng.chance(0.7) ? Tex::Foliage : Tex::Facade, side * float(rng.uniform(35, 60)), 0,
          (s.z0 + s.z1) / 2, {10, float(rng.uniform(8, 20)), s.z1 - s.z0}, hsv(float(rng.uniform(0.2, 0.3)), 0.6f, 0.25f), amb_d() - 1, amb_n() + 0.5f);
    for (float z = s.z0 + float(rng.uniform(0, 30)); z < s.z1; z += float(rng.uniform(30, 50)))
      cyl(vid::kUtilityPole, Tex::Bark, side * (rh + 1.5f), 0, z, 0.13f, 8, glm::vec3(0.3f, 0.22f, 0.15f), amb_d() - 1, amb_n());
    if (rng.chance(0.2) || showcase) pole_with(side * (rh + 0.7f), showcase ? float(rng.uniform(12, 20)) : float(rng.uniform(s.z0, s.z1)), 0);
    if (rng.chance(0.25)) person(side * (rh + 0.6f), float(rng.uniform(s.z0, s.z1)), {0, 0, float(rng.uniform(-1.4, 1.4))});
  }
};

}  // namespace

const Segment& segment_at(const Drive& d, float z) {
  for (const auto& s : d.segments)
    if (z < s.z1) return s;
  return d.segments.back();
}

Drive generate_drive(uint64_t seed, bool night, int frames) {
  Drive d;
  d.seed = seed;
  d.night = night;
  Rng rng(mix(seed, 0xd41e));
  d.step = float(rng.uniform(1.5, 2.5));
  d.cam_height = float(rng.uniform(1.6, 1.9));
  d.pitch = float(rng.uniform(-0.02, 0.04));
  d.ambient_temp_day = float(rng.uniform(10, 24));
  d.ambient_temp_night = d.ambient_temp_day - float(rng.uniform(3, 6));
  float el = float(rng.uniform(0.35, 1.1)), az = float(rng.uniform(-2.5, 2.5));
  d.sun_dir = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  d.overcast = rng.chance(0.35) ? float(rng.uniform(0.5, 1.0)) : float(rng.uniform(0, 0.2));
  float length = frames * d.step + 140;
  Builder b{d, rng};
  for (float z = -30; z < length;) {
    Segment s;
    s.z0 = z;
    s.z1 = z + float(rng.uniform(35, 70));
    bool first = d.segments.empty() || (d.segments.size() == 1 && z < 10);
    if (z < 0) s.z1 = 10;  // the stretch behind the camera
    if (first) {
      s.urban[0] = false;  // the opening stretch shows both kinds of side
      s.urban[1] = true;
      s.z1 = std::max(s.z1, 60.f);
    } else {
      bool town = rng.chance(0.55);
      s.urban[0] = town ? rng.chance(0.85) : rng.chance(0.1);
      s.urban[1] = town ? rng.chance(0.85) : rng.chance(0.1);
    }
    s.road_half = (s.urban[0] || s.urban[1]) ? float(rng.uniform(4.8, 6.0)) : float(rng.uniform(3.2, 3.8));
    s.crosswalk = s.urban[1] && rng.chance(0.4);
    s.crosswalk_z = float(rng.uniform(s.z0 + 5, s.z1 - 5));
    d.segments.push_back(s);
    z = s.z1;
  }
  for (size_t i = 0; i < d.segments.size(); ++i) {
    bool showcase = d.segments[i].z0 <= 10 && d.segments[i].z1 > 10;
    for (int side = 0; side < 2; ++side) {
      if (d.segments[i].urban[side]) b.urban_side(d.segments[i], side ? 1.f : -1.f, showcase);
      else b.rural_side(d.segments[i], side ? 1.f : -1.f, showcase);
    }
  }
  // Traffic: oncoming cars in the left lane, cars ahead in ours, a cyclist at the edge.
  for (float z = float(rng.uniform(15, 40)); z < length; z += float(rng.uniform(15, 60))) b.car(-1.75f, z, true, true, float(rng.uniform(6, 12)));
  for (float z = float(rng.uniform(14, 30)); z < length; z += float(rng.uniform(30, 90))) b.car(1.75f, z, false, true, float(rng.uniform(10.5, 14)));  // faster than us: never caught up
  for (float z = float(rng.uniform(10, 20)); z < length; z += float(rng.uniform(30, 80))) {
    const auto& s = segment_at(d, z);
    float x = s.road_half - 0.9f;
    bool motor = rng.chance(0.25);
    glm::vec3 vel{0, 0, float(rng.uniform(3, 6))};
    b.bicycle(x, z, float(rng.uniform(-0.2, 0.2)), vel, motor);
    b.person(x, z, vel, motor ? vid::kMotorcyclist : vid::kBicyclist, 0.45f);
  }
  return d;
}

}  // namespace heatnet::synth
