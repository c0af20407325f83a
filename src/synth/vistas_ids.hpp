#pragma once
// Vistas v1.2 ids the synthetic world labels with (see reference/vistas_to_freiburg13.tsv).
#include <cstdint>

namespace heatnet::synth::vid {
inline constexpr uint8_t kCurb = 2, kFence = 3, kGuardRail = 4, kWall = 6, kCrosswalkPlain = 8, kParking = 10,
                         kRoad = 13, kSidewalk = 15, kBuilding = 17, kPerson = 19, kBicyclist = 20, kMotorcyclist = 21,
                         kZebra = 23, kMarking = 24, kSky = 27, kTerrain = 29, kVegetation = 30, kBench = 33,
                         kBillboard = 35, kHydrant = 38, kJunctionBox = 39, kMailbox = 40, kManhole = 41,
                         kStreetLight = 44, kPole = 45, kUtilityPole = 47, kTrafficLight = 48, kSignFront = 50,
                         kTrashCan = 51, kBicycle = 52, kBus = 54, kCar = 55, kMotorcycle = 57, kTruck = 61,
                         kUnlabeled = 65;
}  // namespace heatnet::synth::vid
