#include "run_folder.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "heatnet/error.hpp"

namespace heatnet::train {
namespace fs = std::filesystem;

void append_csv(const fs::path& path, const std::string& header, const std::string& row) {
  bool fresh = !fs::exists(path);
  std::ofstream out(path, std::ios::app);
  if (!out) throw InputError(path.string() + ": cannot append");
  if (fresh) out << header << "\n";
  out << row << "\n";
}

std::vector<Curve> read_csv_columns(const fs::path& path, const std::string& x_column, const std::vector<std::string>& y_columns) {
  std::vector<Curve> curves;
  for (const auto& y : y_columns) curves.push_back({y, {}, {}});
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return curves;
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  auto index = [&](const std::string& n) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == n) return int(i);
    return -1;
  };
  int xi = index(x_column);
  std::vector<int> yi;
  for (const auto& y : y_columns) yi.push_back(index(y));
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      double d = std::strtod(cell.c_str(), &end);
      v.push_back(end == cell.c_str() ? NAN : d);
    }
    if (xi < 0 || size_t(xi) >= v.size()) continue;
    for (size_t k = 0; k < yi.size(); ++k)
      if (yi[k] >= 0 && size_t(yi[k]) < v.size() && std::isfinite(v[size_t(yi[k])])) {
        curves[k].x.push_back(v[size_t(xi)]);
        curves[k].y.push_back(v[size_t(yi[k])]);
      }
  }
  std::erase_if(curves, [](const Curve& c) { return c.x.empty(); });
  return curves;
}

ProgressBar::ProgressBar(std::string label, int64_t start, int64_t total, bool enabled)
    : label_(std::move(label)), start_(start), total_(total), enabled_(enabled), tty_(isatty(2) != 0),
      t0_(std::chrono::steady_clock::now()), last_(t0_) {}

void ProgressBar::update(int64_t done, const std::string& detail) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  int decile = int(10 * done / std::max<int64_t>(1, total_));
  if (tty_ ? (now - last_ < std::chrono::milliseconds(250) && done < total_) : decile == last_decile_) return;
  last_ = now, last_decile_ = decile;
  double secs = std::chrono::duration<double>(now - t0_).count();
  double rate = secs > 0 ? double(done - start_) / secs : 0;
  double eta = rate > 0 ? double(total_ - done) / rate : 0;
  const int width = 24;
  int filled = int(width * done / std::max<int64_t>(1, total_));
  std::string bar(size_t(filled), '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "%s%s [%s] %lld/%lld  %.2f it/s  ETA %dm%02ds  %s%s", tty_ ? "\r" : "", label_.c_str(), bar.c_str(),
               (long long)done, (long long)total_, rate, int(eta) / 60, int(eta) % 60, detail.c_str(), tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (enabled_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace heatnet::train
