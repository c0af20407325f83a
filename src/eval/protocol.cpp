#include "heatnet/eval/protocol.hpp"

#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"

namespace heatnet::eval {
namespace {

std::vector<int> identity_predictions() {
  std::vector<int> m(data::kNumClasses);
  for (int c = 0; c < data::kNumClasses; ++c) m[size_t(c)] = c;
  return m;
}

// Short names for table columns (the palette's full names are "road/parking" and so on).
std::vector<std::string> fr13_names() {
  return {"road", "sidewalk", "building", "curb", "fence", "pole", "vegetation",
          "terrain", "sky", "person", "car", "bicycle", "background"};
}

}  // namespace

Protocol freiburg_protocol() {
  Protocol p;
  p.name = "freiburg";
  p.classes = data::kNumClasses;
  for (int c = 0; c < data::kScoredClasses; ++c) p.scored.push_back(c);
  p.names = fr13_names();
  p.label_map = identity_predictions();
  p.label_map.push_back(-1);  // 13: ignore
  p.prediction_map = identity_predictions();
  return p;
}

Protocol mf_protocol(bool rtfnet_convention) {
  Protocol p;
  p.name = rtfnet_convention ? "mf-rtfnet" : "mf-mfnet";
  p.classes = data::kMfClasses;
  p.scored = rtfnet_convention ? std::vector<int>{0, 1, 2, 3} : std::vector<int>{1, 2, 3};
  for (int c = 0; c < data::kMfClasses; ++c) {
    p.names.emplace_back(data::mf_name(c));
    p.label_map.push_back(c);
  }
  for (int c = 0; c < data::kNumClasses; ++c) p.prediction_map.push_back(data::fr13_to_mf(c));
  p.night_from_mf_name = true;
  return p;
}

Protocol bdd_protocol() {
  Protocol p = freiburg_protocol();
  p.name = "bdd";
  p.label_map.assign(256, -1);
  for (int id = 0; id < 256; ++id) {
    int c = data::bdd_to_fr13(id);
    p.label_map[size_t(id)] = c < data::kNumClasses ? c : -1;
  }
  return p;
}

std::vector<std::string> protocol_names() { return {"freiburg", "mf", "mf-mfnet", "mf-rtfnet", "bdd"}; }

Protocol protocol_by_name(const std::string& name) {
  if (name == "freiburg") return freiburg_protocol();
  if (name == "mf" || name == "mf-mfnet") return mf_protocol(false);
  if (name == "mf-rtfnet") return mf_protocol(true);
  if (name == "bdd") return bdd_protocol();
  std::string list;
  for (const auto& n : protocol_names()) list += (list.empty() ? "" : ", ") + n;
  throw UsageError("unknown evaluation protocol '" + name + "' (known: " + list + ")");
}

}  // namespace heatnet::eval
