#include "heatnet/data/mf.hpp"

#include <fstream>

#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"

namespace heatnet::data {

namespace fs = std::filesystem;

std::vector<MfSample> list_mf(const fs::path& root, const std::string& split) {
  fs::path list = root / (split + ".txt");
  std::ifstream in(list);
  if (!in) throw InputError(list.string() + ": missing split list");
  std::vector<MfSample> out;
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    if (line.size() > 4 && line.compare(line.size() - 4, 4, ".png") == 0) line.resize(line.size() - 4);
    MfSample s;
    s.name = line;
    s.image = root / "images" / (line + ".png");
    s.label = root / "labels" / (line + ".png");
    char dn = line.back();
    if (dn != 'D' && dn != 'N') throw InputError(list.string() + ": name '" + line + "' does not end in D or N");
    s.night = dn == 'N';
    if (!fs::exists(s.image)) throw InputError(s.image.string() + ": missing (listed in " + list.string() + ")");
    if (!fs::exists(s.label)) throw InputError(s.label.string() + ": missing (listed in " + list.string() + ")");
    out.push_back(std::move(s));
  }
  return out;
}

MfFrame load_mf(const MfSample& s) {
  auto im = io::read_image(s.image, {4, 8});
  MfFrame f;
  f.rgb = io::Image::make(im.width, im.height, 3, 8);
  f.thermal = io::Image::make(im.width, im.height, 1, 8);
  for (size_t i = 0; i < size_t(im.width) * im.height; ++i) {
    for (int c = 0; c < 3; ++c) f.rgb.u8[i * 3 + c] = im.u8[i * 4 + c];
    f.thermal.u8[i] = im.u8[i * 4 + 3];
  }
  auto lab = io::read_label_png(s.label, {1, 8, im.width, im.height});
  for (auto v : lab.u8)
    if (v >= kMfClasses) throw InputError(s.label.string() + ": MF label id " + std::to_string(v) + " out of range 0..8");
  f.label = std::move(lab.u8);
  return f;
}

}  // namespace heatnet::data
