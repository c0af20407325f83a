// The target-based baseline (calib/target.hpp): circle-grid detection and OpenCV calibration.
#include "heatnet/calib/target.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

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

// The grey-level centroid of the dark circle around `c`. The board around it is fitted as a
// plane (light level and its gradient: thermal vignetting would otherwise pull every centre
// towards the image centre, a focal-length bias) over the ring between the circle and radius
// `r` (which holds no neighbour); weights (plane - I) / (plane - dark) clamped to [0, 1] over
// a disc of the circle's radius (from its weight sum) plus 1.5 px of blur; re-centred each
// time. Anti-aliased edges make this the centroid of the circle's image, free of the contour
// quantisation of the blob detector.
glm::dvec2 grey_centroid(const cv::Mat& g, glm::dvec2 c, double r) {
  double rad = 0.6 * r;
  for (int it = 0; it < 4; ++it) {
    const int x0 = std::max(0, int(std::floor(c.x - r))), x1 = std::min(g.cols - 1, int(std::ceil(c.x + r)));
    const int y0 = std::max(0, int(std::floor(c.y - r))), y1 = std::min(g.rows - 1, int(std::ceil(c.y + r)));
    auto d2 = [&](int x, int y) { return (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y); };
    // Plane I = p0 + p1 dx + p2 dy over the ring rad + 1 .. r (normal equations).
    cv::Matx33d A = cv::Matx33d::zeros();
    cv::Vec3d rhs(0, 0, 0);
    std::vector<uint8_t> inner;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double q = d2(x, y);
        if (q <= rad * rad) inner.push_back(g.at<uint8_t>(y, x));
        if (q > r * r || q < (rad + 1) * (rad + 1)) continue;
        const cv::Vec3d v(1, x - c.x, y - c.y);
        A += v * v.t();
        rhs += v * double(g.at<uint8_t>(y, x));
      }
    if (inner.size() < 5 || A(0, 0) < 8) return c;
    cv::Vec3d pl;
    if (!cv::solve(A, rhs, pl, cv::DECOMP_CHOLESKY)) return c;
    std::sort(inner.begin(), inner.end());
    const double dark = inner[inner.size() / 20], span = pl[0] - dark;
    if (span < 8) return c;
    double sw = 0, sx = 0, sy = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (d2(x, y) > rad * rad) continue;
        const double light = pl[0] + pl[1] * (x - c.x) + pl[2] * (y - c.y);
        const double w = std::clamp((light - g.at<uint8_t>(y, x)) / span, 0.0, 1.0);
        sw += w;
        sx += w * x;
        sy += w * y;
      }
    if (!(sw > 0)) return c;
    c = {sx / sw, sy / sw};
    rad = std::min(0.75 * r, std::sqrt(sw / 3.14159265358979323846) + 1.5);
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
  p.minDistBetweenBlobs = 2;
  p.minCircularity = 0.5f;
  p.minInertiaRatio = 0.2f;
  p.minConvexity = 0.8f;
  const cv::Size size(grid.cols, grid.rows);
  std::vector<cv::Point2f> pts;
  // Circles only a few pixels across (the small rig's 160x128 thermal camera) are found more
  // reliably on a linearly upsampled copy; centres map back by x = (x' + 0.5) / f - 0.5.
  bool found = false;
  // (Only small images: a full-size RGB frame without a board is not worth 3x its pixels.)
  const int max_f = std::clamp(1000 / std::max(width, height), 1, 3);
  for (int f = 1; f <= max_f && !found; ++f) {
    cv::Mat u = g;
    if (f > 1) cv::resize(g, u, cv::Size(width * f, height * f), 0, 0, cv::INTER_LINEAR);
    // A circle is a small part of an image that holds the whole grid; the board itself, darker
    // than the wall in the inverted thermal image, must not pass for a blob.
    p.maxArea = float(width) * height * float(f * f) / 50;
    const cv::Ptr<cv::FeatureDetector> det = cv::SimpleBlobDetector::create(p);
    found = cv::findCirclesGrid(u, size, pts, cv::CALIB_CB_ASYMMETRIC_GRID, det);
    if (!found) found = cv::findCirclesGrid(u, size, pts, cv::CALIB_CB_ASYMMETRIC_GRID | cv::CALIB_CB_CLUSTERING, det);
    if (found)
      for (auto& q : pts) q = {(q.x + 0.5f) / float(f) - 0.5f, (q.y + 0.5f) / float(f) - 0.5f};
  }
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

glm::dvec2 circle_centroid_bias(glm::dvec3 centre, double radius, const std::array<double, 3>& rvec,
                                const std::array<double, 3>& tvec, const std::array<std::array<double, 3>, 3>& K,
                                const std::array<double, 4>& dist) {
  // The disc as rings x sectors of small cells; each cell's image is two triangles whose
  // areas and centroids give the image region's centroid.
  constexpr int kRings = 12, kSectors = 48;
  std::vector<cv::Point3d> pts{{centre.x, centre.y, centre.z}};
  for (int a = 1; a <= kRings; ++a)
    for (int b = 0; b < kSectors; ++b) {
      const double rr = radius * a / kRings, th = 2 * 3.14159265358979323846 * b / kSectors;
      pts.emplace_back(centre.x + rr * std::cos(th), centre.y + rr * std::sin(th), centre.z);
    }
  const cv::Mat rv = (cv::Mat_<double>(3, 1) << rvec[0], rvec[1], rvec[2]), tv = (cv::Mat_<double>(3, 1) << tvec[0], tvec[1], tvec[2]);
  const cv::Mat Km = (cv::Mat_<double>(3, 3) << K[0][0], K[0][1], K[0][2], K[1][0], K[1][1], K[1][2], K[2][0], K[2][1], K[2][2]);
  const cv::Mat D = (cv::Mat_<double>(4, 1) << dist[0], dist[1], dist[2], dist[3]);
  std::vector<cv::Point2d> q;
  cv::projectPoints(pts, rv, tv, Km, D, q);
  auto at = [&](int a, int b) { return a == 0 ? q[0] : q[size_t(1 + (a - 1) * kSectors + (b % kSectors))]; };
  double area = 0, sx = 0, sy = 0;
  auto tri = [&](cv::Point2d p0, cv::Point2d p1, cv::Point2d p2) {
    const double A = 0.5 * std::abs((p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y));
    area += A;
    sx += A * (p0.x + p1.x + p2.x) / 3;
    sy += A * (p0.y + p1.y + p2.y) / 3;
  };
  for (int a = 0; a < kRings; ++a)
    for (int b = 0; b < kSectors; ++b) {
      tri(at(a, b), at(a + 1, b), at(a + 1, b + 1));
      if (a > 0) tri(at(a, b), at(a + 1, b + 1), at(a, b + 1));
    }
  if (!(area > 0)) return {0, 0};
  return {sx / area - q[0].x, sy / area - q[0].y};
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
  std::vector<std::vector<cv::Point2f>> img_t, img_s_rgb;
  std::vector<size_t> stereo_view;  // index into img_t of each stereo frame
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
      stereo_view.push_back(img_t.size() - 1);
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
  cv::Mat Kr = (cv::Mat_<double>(3, 3) << rig.K_rgb.fx, 0, rig.K_rgb.cx, 0, rig.K_rgb.fy, rig.K_rgb.cy, 0, 0, 1);
  cv::Mat Dr = cv::Mat::zeros(4, 1, CV_64F);
  const cv::TermCriteria term(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12);
  auto arr3 = [](const cv::Mat& m) { return std::array<double, 3>{m.at<double>(0), m.at<double>(1), m.at<double>(2)}; };
  auto K33 = [](const cv::Mat& K) {
    std::array<std::array<double, 3>, 3> out;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out[r][c] = K.at<double>(r, c);
    return out;
  };
  // Detected centres less the perspective / distortion bias of circle centroids under the
  // current estimate of a view.
  auto corrected = [&](const std::vector<cv::Point2f>& pts, const cv::Mat& rvec, const cv::Mat& tvec, const cv::Mat& K,
                       const cv::Mat& D) {
    std::array<double, 4> d{};
    for (int i = 0; i < 4; ++i) d[size_t(i)] = D.at<double>(i);
    std::vector<cv::Point2f> out(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      const glm::dvec2 b = circle_centroid_bias({board[i].x, board[i].y, 0.0}, 0.5 * grid.diam(), arr3(rvec), arr3(tvec), K33(K), d);
      out[i] = {float(pts[i].x - b.x), float(pts[i].y - b.y)};
    }
    return out;
  };
  std::vector<std::vector<cv::Point2f>> cur_t = img_t, cur_rgb = img_s_rgb;
  cv::Mat R, T, E, F;
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<cv::Mat> rvecs, tvecs;
    run.rms_thermal_px = cv::calibrateCamera(obj_t, cur_t, tsize, Kt, Dt, rvecs, tvecs, cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3, term);
    // The pose: both intrinsics fixed, the RGB rectified (no distortion).
    std::vector<std::vector<cv::Point2f>> st;
    for (size_t v : stereo_view) st.push_back(cur_t[v]);
    run.rms_stereo_px = cv::stereoCalibrate(obj_s, cur_rgb, st, Kr, Dr, Kt, Dt, cv::Size(run.width, run.height), R, T, E, F,
                                            cv::CALIB_FIX_INTRINSIC, term);
    if (pass == 2) break;
    for (size_t v = 0; v < img_t.size(); ++v) cur_t[v] = corrected(img_t[v], rvecs[v], tvecs[v], Kt, Dt);
    for (size_t v = 0; v < img_s_rgb.size(); ++v) {
      cv::Mat rv, tv;
      cv::solvePnP(obj_s[v], cur_rgb[v], Kr, Dr, rv, tv);
      cur_rgb[v] = corrected(img_s_rgb[v], rv, tv, Kr, Dr);
    }
  }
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
