#include "heatnet/data/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"

namespace heatnet::data {

namespace {
// splitmix64: portable, unlike std distributions, so a seed gives the same batch everywhere.
struct Rng {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); }
  bool chance(double p) { return uniform() < p; }
};
}  // namespace

float normalise_thermal(double raw) {
  double x = (std::clamp(raw, kThermalMin, kThermalMax) - kThermalMin) / (kThermalMax - kThermalMin);
  return float((x - 0.5) / 0.5);
}

float normalise_rgb(double v) { return float((v / 255.0 - 0.5) / 0.5); }

PreprocessConfig PreprocessConfig::scaled(double s) const {
  auto r = [s](int v) { return int(std::lround(v * s)); };
  PreprocessConfig c = *this;
  c.resize_width = r(resize_width);
  c.resize_height = r(resize_height);
  c.train_columns = {r(train_columns.x0), 0, r(train_columns.width), c.resize_height};
  c.test_columns = {r(test_columns.x0), 0, r(test_columns.width), c.resize_height};
  c.crop_width = std::min(r(crop_width), c.train_columns.width);
  c.crop_height = std::min(r(crop_height), c.resize_height);
  return c;
}

Augment draw_augment(const PreprocessConfig& c, uint64_t seed) {
  Rng rng{seed ^ 0xa06a06a06ull};
  Augment a;
  a.crop = {c.train_columns.x0 + rng.integer(0, c.train_columns.width - c.crop_width),
            c.train_columns.y0 + rng.integer(0, c.train_columns.height - c.crop_height), c.crop_width, c.crop_height};
  a.flip = rng.chance(c.flip_p);
  a.angle_deg = rng.chance(c.rotate_p) ? rng.uniform(-c.max_rotation_deg, c.max_rotation_deg) : 0;
  a.brightness = rng.uniform(1 - c.brightness, 1 + c.brightness);
  a.contrast = rng.uniform(1 - c.contrast, 1 + c.contrast);
  a.saturation = rng.uniform(1 - c.saturation, 1 + c.saturation);
  return a;
}

namespace {

struct Mats {
  cv::Mat rgb, thermal, label;  // CV_32FC3 (0..255), CV_32F (raw counts), CV_8U
};

Mats resized(const RgbtFrame& f, const PreprocessConfig& c) {
  Mats m;
  cv::Mat rgb(f.rgb.height, f.rgb.width, CV_8UC3, const_cast<uint8_t*>(f.rgb.u8.data()));
  cv::Mat th(f.thermal.height, f.thermal.width, CV_16U, const_cast<uint16_t*>(f.thermal.u16.data()));
  cv::Size size(c.resize_width, c.resize_height);
  cv::Mat rgbf, thf;
  rgb.convertTo(rgbf, CV_32FC3);
  th.convertTo(thf, CV_32F);
  cv::resize(rgbf, m.rgb, size, 0, 0, cv::INTER_LINEAR);
  cv::resize(thf, m.thermal, size, 0, 0, cv::INTER_LINEAR);
  if (!f.label.empty()) {
    cv::Mat lab(f.rgb.height, f.rgb.width, CV_8U, const_cast<uint8_t*>(f.label.data()));
    cv::resize(lab, m.label, size, 0, 0, cv::INTER_NEAREST);
  }
  return m;
}

Mats cropped(const Mats& m, const Window& w) {
  cv::Rect r(w.x0, w.y0, w.width, w.height);
  if (r.x < 0 || r.y < 0 || r.x + r.width > m.rgb.cols || r.y + r.height > m.rgb.rows)
    throw InputError("crop window outside the resized image (preprocessing configuration)");
  Mats o;
  o.rgb = m.rgb(r).clone();
  o.thermal = m.thermal(r).clone();
  if (!m.label.empty()) o.label = m.label(r).clone();
  return o;
}

Prepared to_prepared(const Mats& m) {
  Prepared p;
  p.width = m.rgb.cols;
  p.height = m.rgb.rows;
  size_t n = size_t(p.width) * p.height;
  p.rgb.resize(3 * n);
  p.thermal.resize(n);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      size_t i = size_t(y) * p.width + x;
      const auto& c = m.rgb.at<cv::Vec3f>(y, x);
      for (int k = 0; k < 3; ++k) p.rgb[k * n + i] = normalise_rgb(std::clamp(c[k], 0.f, 255.f));
      float t = m.thermal.at<float>(y, x);
      // Pixels without thermal coverage (0) or rotated in from outside stay at the bottom of the range.
      p.thermal[i] = normalise_thermal(t);
    }
  if (!m.label.empty()) p.label.assign(m.label.datastart, m.label.dataend);
  return p;
}

}  // namespace

Prepared prepare_test(const RgbtFrame& f, const PreprocessConfig& c) { return to_prepared(cropped(resized(f, c), c.test_columns)); }

Prepared prepare_train(const RgbtFrame& f, const PreprocessConfig& c, const Augment& a) {
  Mats m = cropped(resized(f, c), a.crop);
  if (a.flip) {
    cv::flip(m.rgb, m.rgb, 1);
    cv::flip(m.thermal, m.thermal, 1);
    if (!m.label.empty()) cv::flip(m.label, m.label, 1);
  }
  if (a.angle_deg != 0) {
    cv::Point2f centre((m.rgb.cols - 1) / 2.0f, (m.rgb.rows - 1) / 2.0f);
    cv::Mat R = cv::getRotationMatrix2D(centre, a.angle_deg, 1.0);
    cv::warpAffine(m.rgb, m.rgb, R, m.rgb.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::warpAffine(m.thermal, m.thermal, R, m.thermal.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    if (!m.label.empty())
      cv::warpAffine(m.label, m.label, R, m.label.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar::all(kIgnore));
  }
  // Colour jitter (RGB only: thermal is a measurement): brightness, contrast about the mean, saturation.
  cv::Scalar mean = cv::mean(m.rgb);
  double grey_mean = (mean[0] + mean[1] + mean[2]) / 3;
  for (int y = 0; y < m.rgb.rows; ++y)
    for (int x = 0; x < m.rgb.cols; ++x) {
      auto& p = m.rgb.at<cv::Vec3f>(y, x);
      float grey = (p[0] + p[1] + p[2]) / 3;
      for (int k = 0; k < 3; ++k) {
        float v = float(grey + (p[k] - grey) * a.saturation);
        v = float((v * a.brightness - grey_mean) * a.contrast + grey_mean);
        p[k] = v;
      }
    }
  return to_prepared(m);
}

}  // namespace heatnet::data
