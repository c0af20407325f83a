#include "heatnet/train/pictures.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"

namespace heatnet::train {
namespace fs = std::filesystem;

namespace {

void write_png(const fs::path& path, const cv::Mat& bgr) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw Error(path.string() + ": PNG encoding failed");
  if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
  io::write_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

const cv::Scalar kPalette[] = {{200, 60, 30}, {40, 140, 240}, {60, 180, 60}, {180, 60, 180}, {30, 200, 200}, {120, 120, 120}};

// One panel: axes, curves, legend. `log_y` plots log10 of positive values.
void panel(cv::Mat& img, cv::Rect area, const std::vector<Curve>& curves, bool log_y, double y_lo, double y_hi,
           const std::string& title) {
  cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);
  cv::putText(img, title, {area.x + 6, area.y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  double x_hi = 1;
  auto tf = [&](double v) { return log_y ? std::log10(std::max(v, 1e-6)) : v; };
  bool auto_y = y_lo >= y_hi;
  if (auto_y) y_lo = 1e300, y_hi = -1e300;
  for (const auto& c : curves)
    for (size_t i = 0; i < c.x.size(); ++i) {
      if (!std::isfinite(c.y[i])) continue;
      x_hi = std::max(x_hi, c.x[i]);
      if (auto_y) y_lo = std::min(y_lo, tf(c.y[i])), y_hi = std::max(y_hi, tf(c.y[i]));
    }
  if (!(y_hi > y_lo)) y_lo -= 0.5, y_hi += 0.5;
  const int m = 28;
  cv::Rect plot(area.x + m, area.y + m, area.width - 2 * m, area.height - 2 * m);
  auto px = [&](double x, double y) {
    return cv::Point(plot.x + int(x / x_hi * plot.width), plot.y + plot.height - int((tf(y) - y_lo) / (y_hi - y_lo) * plot.height));
  };
  char buf[64];
  std::snprintf(buf, sizeof buf, log_y ? "%.3g" : "%.0f", log_y ? std::pow(10.0, y_hi) : y_hi);
  cv::putText(img, buf, {area.x + 2, plot.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof buf, log_y ? "%.3g" : "%.0f", log_y ? std::pow(10.0, y_lo) : y_lo);
  cv::putText(img, buf, {area.x + 2, plot.y + plot.height}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof buf, "%.0f iterations", x_hi);
  cv::putText(img, buf, {plot.x + plot.width - 110, area.y + area.height - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (size_t k = 0; k < curves.size(); ++k) {
    const auto& c = curves[k];
    cv::Scalar col = kPalette[k % 6];
    for (size_t i = 1; i < c.x.size(); ++i)
      if (std::isfinite(c.y[i]) && std::isfinite(c.y[i - 1])) cv::line(img, px(c.x[i - 1], c.y[i - 1]), px(c.x[i], c.y[i]), col, 1, cv::LINE_AA);
    if (c.x.size() == 1 && std::isfinite(c.y[0])) cv::circle(img, px(c.x[0], c.y[0]), 2, col, -1);
    cv::putText(img, c.name, {plot.x + 8 + int(k) * 110, plot.y + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, col, 1, cv::LINE_AA);
  }
}

cv::Mat colours(const std::vector<int32_t>& ids, int w, int h) {
  cv::Mat out(h, w, CV_8UC3);
  const auto& cls = data::fr13_classes();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int id = ids[size_t(y) * w + x];
      auto c = cls[size_t(std::clamp(id, 0, 13))].rgb;
      out.at<cv::Vec3b>(y, x) = {c[2], c[1], c[0]};
    }
  return out;
}

uchar to8(float v) { return uchar(std::clamp((v * 0.5f + 0.5f) * 255.0f, 0.0f, 255.0f)); }

}  // namespace

void write_curves_png(const fs::path& path, const std::vector<Curve>& losses, const std::vector<Curve>& miou) {
  cv::Mat img(520, 720, CV_8UC3, cv::Scalar(255, 255, 255));
  panel(img, {4, 4, 712, 254}, losses, true, 0, 0, "training losses");
  panel(img, {4, 262, 712, 254}, miou, false, 0, 100, "test mIoU (%)");
  write_png(path, img);
}

void write_label_colours_png(const fs::path& path, const std::vector<int32_t>& ids, int width, int height) {
  write_png(path, colours(ids, width, height));
}

void write_samples_png(const fs::path& path, const std::vector<data::Prepared>& frames, const std::vector<std::vector<int32_t>>& predicted) {
  std::vector<cv::Mat> rows;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    const int w = f.width, h = f.height;
    cv::Mat rgb(h, w, CV_8UC3), th(h, w, CV_8UC3);
    const size_t plane = size_t(w) * h;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        size_t k = size_t(y) * w + x;
        rgb.at<cv::Vec3b>(y, x) = {to8(f.rgb[2 * plane + k]), to8(f.rgb[plane + k]), to8(f.rgb[k])};
        uchar t = to8(f.thermal[k]);
        th.at<cv::Vec3b>(y, x) = {t, t, t};
      }
    std::vector<int32_t> truth(f.label.begin(), f.label.end());
    cv::Mat row;
    cv::hconcat(std::vector<cv::Mat>{rgb, th, colours(truth, w, h), colours(predicted[i], w, h)}, row);
    rows.push_back(row);
  }
  if (rows.empty()) return;
  cv::Mat all;
  cv::vconcat(rows, all);
  write_png(path, all);
}

}  // namespace heatnet::train
