#pragma once
// A fresh folder under the system temp dir, removed at scope exit.
#include <filesystem>
#include <random>
#include <string>

namespace heatnet::test {
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() / ("heatnet-" + tag + "-" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignore;
    std::filesystem::remove_all(path, ignore);
  }
};
}  // namespace heatnet::test
