#pragma once
// A tiny synthetic world rendered once per test process, and a config that trains on it with
// synth's ground truth as the day labels.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "heatnet/synth/synth.hpp"
#include "heatnet/train/config.hpp"

namespace heatnet::test {

// This process's scratch root, removed when the process exits (else every test run leaves a
// rendered world in the temp folder).
inline const std::filesystem::path& scratch_root() {
  struct Root {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("heatnet_train_test_" + std::to_string(::getpid()));
    ~Root() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

inline std::filesystem::path scratch(const std::string& name) {
  auto dir = scratch_root() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline const std::filesystem::path& tiny_world() {
  static const std::filesystem::path dir = [] {
    auto d = scratch("world");
    synth::SynthOptions o;
    o.out = d;
    o.preset = "tiny";
    o.seed = 3;
    synth::run_synth(o);
    return d;
  }();
  return dir;
}

inline train::TrainConfig tiny_config(const std::string& preset, const std::string& modality) {
  train::TrainConfig c;
  c.name = "test";
  c.model.preset = preset;
  c.model.modality = modality;
  c.optimizer.name = "adam";
  c.optimizer.lr = 2e-3f;
  c.data.train_root = tiny_world() / "freiburg" / "train";
  c.data.label_root = tiny_world() / "freiburg_gt" / "train";
  c.data.test_root = tiny_world() / "freiburg" / "test";
  c.data.scale = 0.125;
  c.batch = 2;
  c.epochs = 6;
  c.log_every = 1;
  return c;
}

}  // namespace heatnet::test
