#pragma once
// The 13 Freiburg Thermal classes (+ ignore), their palette, and the maps from Mapillary Vistas
// v1.2 (66 ids) and BDD100K (19 Cityscapes train ids) to them and from them to MF's ids.
// Tables follow ../shared/REFERENCE.md and reference/vistas_to_freiburg13.tsv.
#include <array>
#include <cstdint>
#include <string_view>

namespace heatnet::data {

inline constexpr int kNumClasses = 13;    // 0..12 are predicted
inline constexpr int kScoredClasses = 12; // 0..11 are scored; 12 (background) is not
inline constexpr uint8_t kIgnore = 13;    // labels only

enum Fr13 : uint8_t {
  kRoad = 0, kSidewalk, kBuilding, kCurb, kFence, kPole, kVegetation, kTerrain, kSky, kPerson, kCar, kBicycle,
  kBackground
};

struct ClassInfo {
  std::string_view name;
  std::array<uint8_t, 3> rgb;
};
// Index 0..13 (13 = ignore).
const std::array<ClassInfo, 14>& fr13_classes();

inline constexpr int kVistasClasses = 66;
std::string_view vistas_name(int vistas_id);
// Vistas v1.2 id -> 13-class id (unlisted -> 12, unlabeled 65 -> 13); out-of-range -> 13.
uint8_t vistas_to_fr13(int vistas_id);

// BDD100K / Cityscapes train id (0..18, 255 unknown) -> 13-class id; others -> 13.
uint8_t bdd_to_fr13(int train_id);

// MF ids: 0 unlabeled, 1 car, 2 person, 3 bike, 4 curve, 5 car_stop, 6 guardrail, 7 color_cone, 8 bump.
inline constexpr int kMfClasses = 9;
std::string_view mf_name(int mf_id);
// 13-class id -> MF id, as the MF evaluation maps predictions: curb->4 (curve), person->2,
// vehicle->1, two-wheeler->3, everything else (ignore included) -> 0.
uint8_t fr13_to_mf(int fr13_id);

}  // namespace heatnet::data
