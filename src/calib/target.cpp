// The target-based baseline (calib/target.hpp): circle-grid detection and OpenCV calibration.
#include "heatnet/calib/target.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "heatnet/error.hpp"
#include "heatnet/io/image.hpp"

namespace heatnet::calib {
namespace fs = std::filesystem;

namespace {

std::string key_of(const fs::path& file, const std::string& folder) {
  const std::string stem = file.stem().string(), prefix = folder + "_";
  return stem.rfind(prefix, 0) == 0 ? stem.substr(prefix.size()) : stem;
}

std::map<std::string, fs::path> pngs_by_key(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": no such folder");
  std::map<std::string, fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".png") out[key_of(e.path(), dir.filename().string())] = e.path();
  if (out.empty()) throw InputError(dir.string() + ": no .png images");
  return out;
}

std::vector<uint8_t> grey8(const io::Image& im) {
  std::vector<uint8_t> g(size_t(im.width) * im.height);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      auto s = [&](int c) { return im.bits == 16 ? im.at16(x, y, c) / 257.0 : double(im.at8(x, y, c)); };
      const double v = im.channels >= 3 ? 0.299 * s(0) + 0.587 * s(1) + 0.114 * s(2) : s(0);
      g[size_t(y) * im.width + x] = uint8_t(std::clamp(std::lround(v), 0L, 255L));
    }
  return g;
}

// The grey-level centroid of the dark circle around `c`: weights (background - I) clamped to
// [0, 1] of the local contrast, over a disc of radius `r` that holds the circle and no
// neighbour; re-centred twice. Anti-aliased edges make this the centroid of the circle's
// image, free of the contour quantisation of the blob detector.
glm::dvec2 grey_centroid(const cv::Mat& g, glm::dvec2 c, double r) {
  for (int it = 0; it < 3; ++it) {
    const int x0 = std::max(0, int(std::floor(c.x - r))), x1 = std::min(g.cols - 1, int(std::ceil(c.x + r)));
    const int y0 = std::max(0, int(std::floor(c.y - r))), y1 = std::min(g.rows - 1, int(std::ceil(c.y + r)));
    std::vector<uint8_t> v;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if ((x - c.x) * (x - c.x) + (y - c.y) * (y - c.y) <= r * r) v.push_back(g.at<uint8_t>(y, x));
    if (v.size() < 5) return c;
    std::sort(v.begin(), v.end());
    const double dark = v[v.size() / 50], light = v[v.size() * 9 / 10];
    if (light - dark < 8) return c;
    double sw = 0, sx = 0, sy = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if ((x - c.x) * (x - c.x) + (y - c.y) * (y - c.y) > r * r) continue;
        const double w = std::clamp((light - g.at<uint8_t>(y, x)) / (light - dark), 0.0, 1.0);
        sw += w;
        sx += w * x;
        sy += w * y;
      }
    if (!(sw > 0)) return c;
    c = {sx / sw, sy / sw};
  }
  return c;
}

}  // namespace

std::vector<uint8_t> thermal_to_8bit(const std::vector<uint16_t>& raw, bool invert) {
  std::vector<uint16_t> sorted(raw);
  std::vector<uint8_t> out(raw.size(), 0);
  if (raw.empty()) return out;
  std::sort(sorted.begin(), sorted.end());
  const double lo = sorted[sorted.size() / 100], hi = sorted[std::min(sorted.size() - 1, sorted.size() * 995 / 1000)];
  const double span = std::max(1.0, hi - lo);
  for (size_t i = 0; i < raw.size(); ++i) {
    double v = std::clamp((raw[i] - lo) / span, 0.0, 1.0) * 255;
    out[i] = uint8_t(std::lround(invert ? 255 - v : v));
  }
  return out;
}

bool find_circle_grid(const std::vector<uint8_t>& grey, int width, int height, const CircleGrid& grid,
                      std::vector<glm::dvec2>& centres, bool refine) {
  const cv::Mat g(height, width, CV_8U, const_cast<uint8_t*>(grey.data()));
  cv::SimpleBlobDetector::Params p;
  p.minThreshold = 20;
  p.maxThreshold = 235;
  p.thresholdStep = 8;
  p.minArea = 4;
  p.maxArea = float(width) * height / 8;
  p.minDistBetweenBlobs = 2;
  p.minCircularity = 0.5f;
  p.minInertiaRatio = 0.2f;
  p.minConvexity = 0.8f;
  const cv::Ptr<cv::FeatureDetector> det = cv::SimpleBlobDetector::create(p);
  std::vector<cv::Point2f> pts;
  const cv::Size size(grid.cols, grid.rows);
  bool found = cv::findCirclesGrid(g, size, pts, cv::CALIB_CB_ASYMMETRIC_GRID, det);
  if (!found) found = cv::findCirclesGrid(g, size, pts, cv::CALIB_CB_ASYMMETRIC_GRID | cv::CALIB_CB_CLUSTERING, det);
  if (!found || pts.size() != size_t(grid.cols) * grid.rows) return false;
  centres.assign(pts.size(), {});
  for (size_t i = 0; i < pts.size(); ++i) centres[i] = {pts[i].x, pts[i].y};
  if (!refine) return true;
  // Disc radius: 0.6 of the nearest other centre (diagonal neighbours are 1.41 s apart, the
  // circles 0.8 s across on synth's board; a real board's ratio is similar).
  std::vector<glm::dvec2> refined(centres.size());
  for (size_t i = 0; i < centres.size(); ++i) {
    double nearest = 1e30;
    for (size_t j = 0; j < centres.size(); ++j)
      if (j != i) nearest = std::min(nearest, glm::length(centres[j] - centres[i]));
    refined[i] = grey_centroid(g, centres[i], 0.6 * nearest);
  }
  centres = refined;
  return true;
}

TargetRun calibrate_target(const fs::path& dir, const RigFile& rig, const CircleGrid& grid) {
  const auto rgb = pngs_by_key(dir / "fl_rgb"), ir = pngs_by_key(dir / "fl_ir");
  for (const auto& [k, path] : rgb)
    if (!ir.count(k))
      throw InputError(path.string() + ": no matching thermal frame (expected " + (dir / "fl_ir" / ("fl_ir_" + k + ".png")).string() + ")");
  for (const auto& [k, path] : ir)
    if (!rgb.count(k))
      throw InputError(path.string() + ": no matching left RGB frame (expected " + (dir / "fl_rgb" / ("fl_rgb_" + k + ".png")).string() + ")");
  std::vector<cv::Point3f> board;
  for (int i = 0; i < grid.rows; ++i)
    for (int j = 0; j < grid.cols; ++j) board.emplace_back(float((2 * j + i % 2) * grid.spacing), float(i * grid.spacing), 0.f);
  auto to_cv = [](const std::vector<glm::dvec2>& c) {
    std::vector<cv::Point2f> out;
    for (const auto& q : c) out.emplace_back(float(q.x), float(q.y));
    return out;
  };
  TargetRun run;
  std::vector<std::vector<cv::Point3f>> obj_t, obj_s;
  std::vector<std::vector<cv::Point2f>> img_t, img_s_rgb, img_s_t;
  for (const auto& [k, rgb_path] : rgb) {
    const io::Image l = io::read_image(rgb_path);
    if (run.images == 0) run.width = l.width, run.height = l.height;
    if (l.width != run.width || l.height != run.height)
      throw InputError(rgb_path.string() + ": RGB image size differs from the first image's");
    const fs::path& ir_path = ir.at(k);
    const io::Image t = io::read_image(ir_path);
    if (t.width != rig.thermal_width || t.height != rig.thermal_height || t.channels != 1)
      throw InputError(ir_path.string() + ": thermal image is " + std::to_string(t.width) + "x" + std::to_string(t.height) + "x" +
                       std::to_string(t.channels) + ", the rig says " + std::to_string(rig.thermal_width) + "x" +
                       std::to_string(rig.thermal_height) + "x1");
    ++run.images;
    std::vector<uint16_t> raw(size_t(t.width) * t.height);
    for (size_t i = 0; i < raw.size(); ++i) raw[i] = t.bits == 16 ? t.u16[i] : uint16_t(t.u8[i]);
    std::vector<glm::dvec2> cr, ct;
    const bool fr = find_circle_grid(grey8(l), l.width, l.height, grid, cr);
    const bool ft = find_circle_grid(thermal_to_8bit(raw), t.width, t.height, grid, ct);
    run.found_rgb += fr;
    run.found_thermal += ft;
    if (ft) {
      obj_t.push_back(board);
      img_t.push_back(to_cv(ct));
    }
    if (fr && ft) {
      ++run.found_both;
      obj_s.push_back(board);
      img_s_rgb.push_back(to_cv(cr));
      img_s_t.push_back(to_cv(ct));
    }
  }
  const std::string pattern = std::to_string(grid.cols) + "x" + std::to_string(grid.rows);
  if (run.found_rgb == 0)
    throw InputError((dir / "fl_rgb").string() + ": no " + pattern + " circle grid found in any of " + std::to_string(run.images) + " images");
  if (run.found_thermal == 0)
    throw InputError((dir / "fl_ir").string() + ": no " + pattern + " circle grid found in any of " + std::to_string(run.images) + " images");
  if (run.found_both < 3)
    throw InputError(dir.string() + ": the " + pattern + " grid was found in both cameras in only " + std::to_string(run.found_both) +
                     " frames (at least 3 needed)");
  // Thermal intrinsics: the rig file's guess to start from, k3 fixed at 0.
  const cv::Size tsize(rig.thermal_width, rig.thermal_height);
  cv::Mat Kt = (cv::Mat_<double>(3, 3) << rig.initial.fx, 0, rig.initial.cx, 0, rig.initial.fy, rig.initial.cy, 0, 0, 1);
  cv::Mat Dt = cv::Mat::zeros(4, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  const cv::TermCriteria term(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12);
  run.rms_thermal_px = cv::calibrateCamera(obj_t, img_t, tsize, Kt, Dt, rvecs, tvecs,
                                           cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3, term);
  // The pose: both intrinsics fixed, the RGB rectified (no distortion).
  cv::Mat Kr = (cv::Mat_<double>(3, 3) << rig.K_rgb.fx, 0, rig.K_rgb.cx, 0, rig.K_rgb.fy, rig.K_rgb.cy, 0, 0, 1);
  cv::Mat Dr = cv::Mat::zeros(4, 1, CV_64F), R, T, E, F;
  run.rms_stereo_px = cv::stereoCalibrate(obj_s, img_s_rgb, img_s_t, Kr, Dr, Kt, Dt, cv::Size(run.width, run.height), R, T, E, F,
                                          cv::CALIB_FIX_INTRINSIC, term);
  Pose pose;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.R[c][r] = R.at<double>(r, c);
    pose.t[r] = T.at<double>(r);
  }
  ThermalParams& p = run.calib.params;
  p.xi = log_se3(pose);
  p.fx = Kt.at<double>(0, 0);
  p.fy = Kt.at<double>(1, 1);
  p.cx = Kt.at<double>(0, 2);
  p.cy = Kt.at<double>(1, 2);
  for (int i = 0; i < 4; ++i) p.dist[size_t(i)] = Dt.at<double>(i);
  run.calib.K_rgb = rig.K_rgb;
  run.calib.baseline_m = rig.baseline_m;
  return run;
}

std::string target_calib_json(const TargetRun& run, const CircleGrid& grid) {
  nlohmann::json j = nlohmann::json::parse(to_calib_json(run.calib));
  j["target"] = {{"method", "opencv findCirclesGrid (asymmetric) + calibrateCamera (thermal, k3 = 0) + stereoCalibrate (intrinsics fixed)"},
                 {"grid", {grid.cols, grid.rows}},
                 {"spacing_m", grid.spacing},
                 {"images", run.images},
                 {"found_rgb", run.found_rgb},
                 {"found_thermal", run.found_thermal},
                 {"found_both", run.found_both},
                 {"rms_thermal_px", run.rms_thermal_px},
                 {"rms_stereo_px", run.rms_stereo_px}};
  return j.dump(2) + "\n";
}

}  // namespace heatnet::calib
