#include "heatnet/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace heatnet::eval {

SplitScore score(const ConfusionMatrix& m, const Protocol& p) {
  SplitScore s;
  s.iou = m.iou();
  s.miou = mean_iou(s.iou, p.scored);
  return s;
}

SplitScore combine_day_night(const SplitScore& day, const SplitScore& night, const Protocol& p) {
  SplitScore s;
  s.iou.resize(day.iou.size());
  for (size_t c = 0; c < s.iou.size(); ++c) {
    double d = day.iou[c], n = night.iou[c];
    s.iou[c] = (d + n) / 2;  // NaN in either split stays NaN and drops out, as in the authors' code
  }
  s.miou = mean_iou(s.iou, p.scored);
  return s;
}

static std::string pct(double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100 * v);
  return buf;
}

std::string markdown_table(const std::vector<ModelRow>& rows, const Protocol& p, bool per_class) {
  std::string out = "| model | day | night | combined |\n|---|---:|---:|---:|\n";
  for (const auto& r : rows)
    out += "| " + r.model + " | " + pct(r.day.miou) + " | " + pct(r.night.miou) + " | " + pct(r.combined.miou) + " |\n";
  if (!per_class) return out;
  for (const char* split : {"day", "night", "combined"}) {
    out += std::string("\n**") + split + ", IoU per class (%)**\n\n| model |";
    for (int c : p.scored) out += " " + p.names[static_cast<size_t>(c)] + " |";
    out += "\n|---|";
    for (size_t i = 0; i < p.scored.size(); ++i) out += "---:|";
    out += "\n";
    for (const auto& r : rows) {
      const SplitScore& s = split[0] == 'd' ? r.day : split[0] == 'n' ? r.night : r.combined;
      out += "| " + r.model + " |";
      for (int c : p.scored) out += " " + pct(s.iou[static_cast<size_t>(c)]) + " |";
      out += "\n";
    }
  }
  return out;
}

std::string json_report(const std::vector<ModelRow>& rows, const Protocol& p) {
  auto split = [&](const SplitScore& s) {
    nlohmann::json classes = nlohmann::json::object();
    for (int c : p.scored) {
      double v = s.iou[static_cast<size_t>(c)];
      classes[p.names[static_cast<size_t>(c)]] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
    }
    return nlohmann::json{{"miou", std::isnan(s.miou) ? nlohmann::json(nullptr) : nlohmann::json(s.miou)},
                          {"iou", classes}};
  };
  nlohmann::json j = {{"protocol", p.name}, {"models", nlohmann::json::array()}};
  for (const auto& r : rows)
    j["models"].push_back({{"model", r.model}, {"day", split(r.day)}, {"night", split(r.night)}, {"combined", split(r.combined)}});
  return j.dump(2) + "\n";
}

}  // namespace heatnet::eval
