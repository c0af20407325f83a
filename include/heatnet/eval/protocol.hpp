#pragma once
// What a data set's evaluation scores: the confusion-matrix classes, which of them enter the
// mean, and how ground-truth ids and the network's 13-class predictions map onto the matrix.
#include <string>
#include <vector>

namespace heatnet::eval {

struct Protocol {
  std::string name;
  int classes = 0;                  // matrix size
  std::vector<int> scored;          // classes entering the mean
  std::vector<std::string> names;   // one per matrix class
  // Ground-truth id -> matrix class, -1 = not counted (ignore). Ids past the end are bad input.
  std::vector<int> label_map;
  // Predicted 13-class id -> matrix class.
  std::vector<int> prediction_map;
  bool night_from_mf_name = false;  // MF: a name ending in N is a night image
};

// Freiburg Thermal: 13 predicted classes, 0-11 scored (background 12 predicted, not scored),
// ground-truth 13 ignored.
Protocol freiburg_protocol();
// MF (Ha et al.): predictions mapped to MF ids (curb -> curve 4, person 2, vehicle 1,
// two-wheeler 3, the rest unlabeled 0), labels are MF ids 0..8 and all counted; the mean is
// over car, person, bike (MFNet's convention, `rtfnet_convention` false) or over unlabeled,
// car, person, bike (RTFNet's, which counts the unlabeled class in the mean).
Protocol mf_protocol(bool rtfnet_convention);
// BDD100K: labels are Cityscapes train ids (255 unknown) mapped to the 13 classes; scored as
// Freiburg (curb never occurs in BDD's labels, so it is NaN and drops out of the mean).
Protocol bdd_protocol();

// "freiburg", "mf" (= "mf-mfnet"), "mf-rtfnet", "bdd"; UsageError naming the known ones.
Protocol protocol_by_name(const std::string& name);
std::vector<std::string> protocol_names();

}  // namespace heatnet::eval
