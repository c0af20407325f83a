// heatnet eval: score predicted label maps against ground truth by a data set's protocol
// (Freiburg day / night / combined, MF in MFNet's or RTFNet's convention, BDD).
#include <cstdio>

#include "commands.hpp"
#include "heatnet/error.hpp"
#include "heatnet/eval/folder_score.hpp"
#include "heatnet/io/atomic_file.hpp"

namespace heatnet::cli {

void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Score predicted label maps against ground truth (mIoU day / night / combined)");
  cmd->footer(
      "Ground truth: every .png (8-bit ids) or .npy under --labels; in the Freiburg test layout\n"
      "({day|night}/SegmentationClass/*.npy) only those. Each label is matched to the prediction of the\n"
      "same name under --predictions (.png 8-bit or .npy, 13-class ids; a trailing _rgb, _ir, _label(s),\n"
      "_gt, _pred or _mask is ignored). Night: a folder of the label's path contains \"night\" (MF: the\n"
      "name ends in N), unless --condition says. One confusion matrix per split; classes with an empty\n"
      "union are NaN and left out of the mean; combined = per class (day + night) / 2, then the mean.\n"
      "Protocols: freiburg (classes 0-11 scored, background 12 not, label 13 ignored), mf / mf-mfnet\n"
      "(predictions mapped to MF ids; mean over car, person, bike), mf-rtfnet (unlabeled counted in the\n"
      "mean), bdd (Cityscapes train ids mapped to the 13 classes, 255 ignored).");
  struct Args {
    std::string predictions, labels, protocol = "freiburg", condition = "auto", model = "predictions", markdown, json;
    bool per_class = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--predictions", a->predictions, "Folder of predicted label maps")->required()->type_name("DIR");
  cmd->add_option("--labels", a->labels, "Folder of ground-truth label maps")->required()->type_name("DIR");
  cmd->add_option("--protocol", a->protocol, "freiburg | mf | mf-mfnet | mf-rtfnet | bdd (default freiburg)")
      ->check(CLI::IsMember(eval::protocol_names()));
  cmd->add_option("--condition", a->condition, "auto | day | night: which split the images belong to (default auto)")
      ->check(CLI::IsMember({"auto", "day", "night"}));
  cmd->add_option("--model", a->model, "Row name in the table (default: predictions)");
  cmd->add_option("--markdown", a->markdown, "Also write the table (with per-class IoU) as Markdown")->type_name("FILE");
  cmd->add_option("--json", a->json, "Also write the scores as JSON")->type_name("FILE");
  cmd->add_flag("--per-class", a->per_class, "Print per-class IoU too");
  cmd->callback([a] {
    eval::Protocol p = eval::protocol_by_name(a->protocol);
    eval::Condition c = a->condition == "day"     ? eval::Condition::Day
                        : a->condition == "night" ? eval::Condition::Night
                                                  : eval::Condition::Auto;
    eval::FolderScore s = eval::score_prediction_folders(a->predictions, a->labels, p, c);
    std::vector<eval::ModelRow> rows{s.row(a->model, p)};
    std::printf("%s: %d day + %d night images, protocol %s\n\n%s", a->labels.c_str(), s.day_images, s.night_images,
                p.name.c_str(), eval::markdown_table(rows, p, a->per_class).c_str());
    if (!a->markdown.empty()) io::write_atomic(a->markdown, eval::markdown_table(rows, p, true));
    if (!a->json.empty()) io::write_atomic(a->json, eval::json_report(rows, p));
  });
}

}  // namespace heatnet::cli
