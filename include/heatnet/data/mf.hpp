#pragma once
// MF data set (Ha et al. 2017, RTFNet conventions): images/<name>.png with 4 channels R,G,B,T
// (thermal 8-bit), labels/<name>.png with MF ids 0..8, split lists in the root.
#include <filesystem>
#include <string>
#include <vector>

#include "heatnet/io/image.hpp"

namespace heatnet::data {

struct MfSample {
  std::filesystem::path image, label;
  std::string name;  // "00012D"
  bool night = false;  // the name ends in N
};

// The names in <root>/<split>.txt (train, val, test, test_day, test_night). InputError for a
// missing list, a listed image or label that does not exist, or a name without D/N.
std::vector<MfSample> list_mf(const std::filesystem::path& root, const std::string& split);

struct MfFrame {
  io::Image rgb;               // 8-bit, 3 channels
  io::Image thermal;           // 8-bit, 1 channel
  std::vector<uint8_t> label;  // MF ids 0..8
};
MfFrame load_mf(const MfSample& s);

}  // namespace heatnet::data
