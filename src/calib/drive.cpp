// The rig file and the drive folder of `heatnet calibrate` / `heatnet align` (calib/drive.hpp).
#include "heatnet/calib/drive.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "heatnet/error.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"

namespace heatnet::calib {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const json& key(const json& j, const char* k, const std::string& src) {
  auto it = j.find(k);
  if (it == j.end()) throw InputError(src + ": missing key \"" + k + "\"");
  return *it;
}
double number(const json& j, const char* k, const std::string& src) {
  const json& v = key(j, k, src);
  if (!v.is_number()) throw InputError(src + ": key \"" + k + "\" must be a number");
  return v.get<double>();
}
std::array<std::array<double, 3>, 3> mat3(const json& j, const char* k, const std::string& src) {
  const json& m = key(j, k, src);
  std::array<std::array<double, 3>, 3> out;
  if (!m.is_array() || m.size() != 3) throw InputError(src + ": key \"" + k + "\" must be a 3x3 array");
  for (int r = 0; r < 3; ++r) {
    if (!m[r].is_array() || m[r].size() != 3) throw InputError(src + ": key \"" + k + "\" must be a 3x3 array");
    for (int c = 0; c < 3; ++c) {
      if (!m[r][c].is_number()) throw InputError(src + ": key \"" + k + "\" must be a 3x3 array of numbers");
      out[r][c] = m[r][c].get<double>();
    }
  }
  return out;
}

std::string key_of(const fs::path& file, const std::string& folder) {
  std::string stem = file.stem().string();
  const std::string prefix = folder + "_";
  return stem.rfind(prefix, 0) == 0 ? stem.substr(prefix.size()) : stem;
}

std::map<std::string, fs::path> files_by_key(const fs::path& dir, const std::string& ext) {
  std::map<std::string, fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ext) out[key_of(e.path(), dir.filename().string())] = e.path();
  return out;
}

std::vector<float> grey_of(const io::Image& im) {
  std::vector<float> g(size_t(im.width) * im.height);
  const double full = im.bits == 16 ? 65535.0 : 255.0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      auto s = [&](int c) { return im.bits == 16 ? double(im.at16(x, y, c)) : double(im.at8(x, y, c)); };
      double v = im.channels >= 3 ? 0.299 * s(0) + 0.587 * s(1) + 0.114 * s(2) : s(0);
      g[size_t(y) * im.width + x] = float(v / full);
    }
  return g;
}

}  // namespace

RigFile read_rig_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string src = path.string();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::exception&) {
    throw InputError(src + ": not JSON");
  }
  if (!j.is_object()) throw InputError(src + ": not a JSON object");
  RigFile r;
  r.K_rgb = Pinhole::from_K(mat3(j, "K_rgb", src), src + ": key \"K_rgb\"");
  r.baseline_m = number(j, "baseline_m", src);
  if (!(r.baseline_m > 0)) throw InputError(src + ": key \"baseline_m\" must be positive");
  r.thermal_width = int(number(j, "width", src));
  r.thermal_height = int(number(j, "height", src));
  if (r.thermal_width < 8 || r.thermal_height < 8) throw InputError(src + ": keys \"width\"/\"height\" too small");
  if (j.contains("K_thermal")) {
    Pinhole k = Pinhole::from_K(mat3(j, "K_thermal", src), src + ": key \"K_thermal\"");
    r.initial = initial_guess({{{k.fx, 0, k.cx}, {0, k.fy, k.cy}, {0, 0, 1}}});
  } else {
    const double f_mm = number(j, "focal_mm", src), pitch = number(j, "pixel_pitch_mm", src);
    if (!(f_mm > 0) || !(pitch > 0)) throw InputError(src + ": keys \"focal_mm\" and \"pixel_pitch_mm\" must be positive");
    r.initial = initial_guess(f_mm, pitch, r.thermal_width, r.thermal_height);
  }
  if (j.contains("thermal_psf_px")) {
    r.thermal_psf_px = number(j, "thermal_psf_px", src);
    if (!(r.thermal_psf_px >= 0 && r.thermal_psf_px < 10))
      throw InputError(src + ": key \"thermal_psf_px\" must be in [0, 10) thermal pixels");
  }
  return r;
}

std::vector<DriveFrame> list_drive(const fs::path& dir, DepthSource depth, bool need_thermal) {
  const fs::path left = dir / "fl_rgb";
  if (!fs::is_directory(left)) throw InputError(left.string() + ": no such folder (expected the left RGB images)");
  const auto rgb = files_by_key(left, ".png");
  if (rgb.empty()) throw InputError(left.string() + ": no .png images");
  const auto ir = files_by_key(dir / "fl_ir", ".png"), right = files_by_key(dir / "fr_rgb", ".png");
  fs::path depth_dir = fs::is_directory(dir / "depth") ? dir / "depth" : dir / "fl_depth";
  const auto dep = files_by_key(depth_dir, ".npy");
  std::vector<DriveFrame> out;
  for (const auto& [k, path] : rgb) {
    DriveFrame f;
    f.key = k;
    f.rgb_left = path;
    if (need_thermal) {
      auto it = ir.find(k);
      if (it == ir.end())
        throw InputError(path.string() + ": no matching thermal frame (expected " + (dir / "fl_ir" / ("fl_ir_" + k + ".png")).string() + ")");
      f.thermal = it->second;
    }
    if (depth == DepthSource::Stereo) {
      auto it = right.find(k);
      if (it == right.end())
        throw InputError(path.string() + ": no matching right image (expected " + (dir / "fr_rgb" / ("fr_rgb_" + k + ".png")).string() + ")");
      f.rgb_right = it->second;
    } else {
      auto it = dep.find(k);
      if (it == dep.end())
        throw InputError(path.string() + ": no matching depth file (expected " + (depth_dir / (depth_dir.filename().string() + "_" + k + ".npy")).string() + ")");
      f.depth = it->second;
    }
    out.push_back(f);
  }
  return out;
}

FrameData load_frame(const DriveFrame& f, const RigFile& rig, DepthSource depth, bool need_thermal) {
  FrameData d;
  const io::Image l = io::read_image(f.rgb_left);
  d.width = l.width;
  d.height = l.height;
  d.grey = grey_of(l);
  if (depth == DepthSource::Stereo) {
    const io::Image r = io::read_image(f.rgb_right, {0, 0, l.width, l.height});
    const std::vector<float> gr = grey_of(r);
    std::vector<uint8_t> a(d.grey.size()), b(d.grey.size());
    for (size_t i = 0; i < a.size(); ++i) {
      a[i] = uint8_t(std::lround(std::clamp(d.grey[i], 0.0f, 1.0f) * 255));
      b[i] = uint8_t(std::lround(std::clamp(gr[i], 0.0f, 1.0f) * 255));
    }
    d.depth = stereo_depth(a, b, l.width, l.height, rig.K_rgb.fx, rig.baseline_m);
  } else {
    const io::NpyArray a = io::read_npy(f.depth);
    if (a.shape.size() != 2 || a.shape[0] != l.height || a.shape[1] != l.width)
      throw InputError(f.depth.string() + ": depth must be " + std::to_string(l.height) + " x " + std::to_string(l.width));
    d.depth = io::npy_as<float>(a, f.depth);
    for (float& v : d.depth)
      if (!std::isfinite(v) || v < 0) v = 0;
  }
  const fs::path& depth_name = depth == DepthSource::Stereo ? f.rgb_right : f.depth;
  if (std::none_of(d.depth.begin(), d.depth.end(), [](float v) { return v > 0; }))
    throw InputError(depth_name.string() + ": empty depth (no pixel with depth)");
  if (need_thermal) {
    const io::Image t = io::read_image(f.thermal);
    if (t.width != rig.thermal_width || t.height != rig.thermal_height || t.channels != 1)
      throw InputError(f.thermal.string() + ": thermal image is " + std::to_string(t.width) + "x" + std::to_string(t.height) + "x" +
                       std::to_string(t.channels) + ", the rig says " + std::to_string(rig.thermal_width) + "x" +
                       std::to_string(rig.thermal_height) + "x1");
    d.thermal_width = t.width;
    d.thermal_height = t.height;
    d.thermal.resize(size_t(t.width) * t.height);
    for (int y = 0; y < t.height; ++y)
      for (int x = 0; x < t.width; ++x) d.thermal[size_t(y) * t.width + x] = t.bits == 16 ? t.at16(x, y) : t.at8(x, y);
  }
  return d;
}

}  // namespace heatnet::calib

#include <random>

namespace heatnet::calib {

std::vector<fs::path> find_drives(const std::vector<fs::path>& dirs) {
  std::vector<fs::path> out;
  for (const fs::path& d : dirs) {
    if (!fs::is_directory(d)) throw InputError(d.string() + ": no such folder");
    if (fs::is_directory(d / "fl_rgb")) {
      out.push_back(d);
      continue;
    }
    std::vector<fs::path> found;
    for (const auto& e : fs::recursive_directory_iterator(d))
      if (e.is_directory() && e.path().filename() == "fl_rgb") found.push_back(e.path().parent_path());
    if (found.empty()) throw InputError(d.string() + ": no drive folder (with fl_rgb/) under it");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

std::vector<LossPair> load_pairs(const std::vector<fs::path>& dirs, const RigFile& rig, DepthSource depth, int max_pairs,
                                 uint64_t seed, std::vector<std::string>* keys) {
  std::vector<DriveFrame> frames;
  for (const fs::path& d : find_drives(dirs))
    for (DriveFrame f : list_drive(d, depth)) {
      f.key = (d / f.key).string();
      frames.push_back(f);
    }
  if (max_pairs > 0 && int(frames.size()) > max_pairs) {
    std::mt19937_64 g(seed);
    std::shuffle(frames.begin(), frames.end(), g);
    frames.resize(size_t(max_pairs));
    std::sort(frames.begin(), frames.end(), [](const DriveFrame& a, const DriveFrame& b) { return a.key < b.key; });
  }
  const double ratio = rig.K_rgb.fx / rig.initial.fx;
  std::vector<LossPair> out;
  for (const DriveFrame& f : frames) {
    FrameData d = load_frame(f, rig, depth);
    if (!out.empty() && (d.width != out[0].width || d.height != out[0].height))
      throw InputError(f.rgb_left.string() + ": RGB image size differs from the drive's first frame");
    fill_depth_rows(d.depth, d.width, d.height);  // the loss wants depth where the RGB has no texture too
    if (rig.thermal_psf_px > 0) d.grey = blur_grey(d.grey, d.width, d.height, rig.thermal_psf_px * ratio);
    out.push_back(make_loss_pair(d.grey, d.depth, d.width, d.height, d.thermal, d.thermal_width, d.thermal_height, ratio));
    if (keys) keys->push_back(f.key);
  }
  return out;
}

}  // namespace heatnet::calib
