#include "heatnet/data/classes.hpp"

namespace heatnet::data {

const std::array<ClassInfo, 14>& fr13_classes() {
  static const std::array<ClassInfo, 14> t = {{
      {"road/parking", {70, 70, 70}},
      {"ground/sidewalk", {244, 35, 232}},
      {"building", {128, 64, 128}},
      {"curb", {168, 168, 168}},
      {"fence", {0, 255, 255}},
      {"pole/traffic light/sign", {255, 165, 0}},
      {"vegetation", {107, 142, 35}},
      {"terrain", {255, 255, 0}},
      {"sky", {70, 130, 180}},
      {"person/rider", {220, 20, 60}},
      {"car/truck/bus/train", {0, 255, 0}},
      {"bicycle/motorcycle", {190, 153, 153}},
      {"background", {0, 0, 0}},
      {"ignore", {0, 0, 0}},
  }};
  return t;
}

namespace {
// reference/vistas_to_freiburg13.tsv, row by row.
constexpr std::array<std::string_view, kVistasClasses> kVistasNames = {
    "animal--bird",
    "animal--ground-animal",
    "construction--barrier--curb",
    "construction--barrier--fence",
    "construction--barrier--guard-rail",
    "construction--barrier--other-barrier",
    "construction--barrier--wall",
    "construction--flat--bike-lane",
    "construction--flat--crosswalk-plain",
    "construction--flat--curb-cut",
    "construction--flat--parking",
    "construction--flat--pedestrian-area",
    "construction--flat--rail-track",
    "construction--flat--road",
    "construction--flat--service-lane",
    "construction--flat--sidewalk",
    "construction--structure--bridge",
    "construction--structure--building",
    "construction--structure--tunnel",
    "human--person",
    "human--rider--bicyclist",
    "human--rider--motorcyclist",
    "human--rider--other-rider",
    "marking--crosswalk-zebra",
    "marking--general",
    "nature--mountain",
    "nature--sand",
    "nature--sky",
    "nature--snow",
    "nature--terrain",
    "nature--vegetation",
    "nature--water",
    "object--banner",
    "object--bench",
    "object--bike-rack",
    "object--billboard",
    "object--catch-basin",
    "object--cctv-camera",
    "object--fire-hydrant",
    "object--junction-box",
    "object--mailbox",
    "object--manhole",
    "object--phone-booth",
    "object--pothole",
    "object--street-light",
    "object--support--pole",
    "object--support--traffic-sign-frame",
    "object--support--utility-pole",
    "object--traffic-light",
    "object--traffic-sign--back",
    "object--traffic-sign--front",
    "object--trash-can",
    "object--vehicle--bicycle",
    "object--vehicle--boat",
    "object--vehicle--bus",
    "object--vehicle--car",
    "object--vehicle--caravan",
    "object--vehicle--motorcycle",
    "object--vehicle--on-rails",
    "object--vehicle--other-vehicle",
    "object--vehicle--trailer",
    "object--vehicle--truck",
    "object--vehicle--wheeled-slow",
    "void--car-mount",
    "void--ego-vehicle",
    "void--unlabeled",
};
constexpr std::array<uint8_t, kVistasClasses> kVistasToFr13 = {9, 12, 3, 4, 4, 3, 2, 1, 0, 3, 0, 1, 0, 0, 0, 1, 2, 2, 2, 9, 9, 9, 9, 0, 0, 7, 7, 8, 7, 7, 6, 7, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 5, 5, 5, 5, 5, 5, 5, 12, 11, 10, 10, 10, 10, 11, 10, 10, 10, 10, 10, 12, 12, 13};
static_assert(kVistasNames.size() == 66);

// Cityscapes train ids 0..18 (road sidewalk building wall fence pole light sign vegetation
// terrain sky person rider car truck bus train motorcycle bicycle).
constexpr std::array<uint8_t, 19> kBddToFr13 = {0, 1, 2, 2, 4, 5, 5, 5, 6, 7, 8, 9, 9, 10, 10, 10, 10, 11, 11};

constexpr std::array<std::string_view, kMfClasses> kMfNames = {
    "unlabeled", "car", "person", "bike", "curve", "car_stop", "guardrail", "color_cone", "bump"};
}  // namespace

std::string_view vistas_name(int id) { return id >= 0 && id < kVistasClasses ? kVistasNames[id] : "invalid"; }

uint8_t vistas_to_fr13(int id) { return id >= 0 && id < kVistasClasses ? kVistasToFr13[id] : kIgnore; }

uint8_t bdd_to_fr13(int id) { return id >= 0 && id < 19 ? kBddToFr13[id] : kIgnore; }

std::string_view mf_name(int id) { return id >= 0 && id < kMfClasses ? kMfNames[id] : "invalid"; }

uint8_t fr13_to_mf(int id) {
  switch (id) {
    case kCurb: return 4;
    case kPerson: return 2;
    case kCar: return 1;
    case kBicycle: return 3;
    default: return 0;
  }
}

}  // namespace heatnet::data
