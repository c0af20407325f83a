#pragma once
// `heatnet synth`: the synthetic RGB-thermal driving world written in the real data-set layouts
// (Freiburg Thermal train/test, Mapillary Vistas, MF) with the rig's true calibration.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/synth/rig.hpp"

namespace heatnet::synth {

struct Preset {
  std::string name;
  double scale = 1;             // of the authors' image sizes (RGB 1920x650, thermal 640x512, MF 640x480)
  int day_seqs = 1, night_seqs = 1, drives_per_seq = 1, frames_per_drive = 1;
  int test_per_split = 1;       // test/day and test/night each
  int vistas_train = 1, vistas_val = 1;
  int mf_per_split = 1;         // day and night each
};
// "tiny", "small" or "full"; UsageError otherwise.
Preset preset_by_name(const std::string& name);

struct SynthOptions {
  std::filesystem::path out;
  std::string preset = "small";
  uint64_t seed = 1;
  int threads = 0;  // 0 = all hardware threads
  // Frame counts instead of the preset's (0 = the preset's): the tiny demo keeps tiny's image
  // size but needs more than tiny's 3 frames a drive for its models to separate.
  int frames_per_drive = 0, test_per_split = 0, vistas_train = 0;
};

struct SynthStats {
  int train_day = 0, train_night = 0, test_day = 0, test_night = 0, vistas = 0, mf = 0;
  double seconds = 0;
};

// Renders everything under options.out: created if missing; an earlier synth output there is
// replaced; any other non-empty folder is an InputError. Files are written atomically.
// Deterministic: the same seed and preset give identical bytes, whatever the thread count.
SynthStats run_synth(const SynthOptions& options);

// One train frame rendered in memory, for geometry checks: the left camera's 13-class labels
// and depth, and the thermal camera's raw counts and its own 13-class labels. The thermal camera
// is rendered at `thermal_supersample` times its preset resolution (rig.thermal is that camera).
struct DebugFrame {
  Rig rig;
  std::vector<uint8_t> left_labels, thermal_labels;
  std::vector<float> depth;
  std::vector<uint16_t> thermal_raw;
};
DebugFrame render_debug_frame(const std::string& preset, uint64_t seed, bool night, int frame, double thermal_supersample = 1);

}  // namespace heatnet::synth
