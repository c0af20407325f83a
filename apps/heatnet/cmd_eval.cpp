// heatnet eval: score predicted label maps against ground truth by a data set's protocol
// (Freiburg day / night / combined, MF in MFNet's or RTFNet's convention, BDD).
#include <cstdio>

#include "commands.hpp"
#include "heatnet/error.hpp"
#include "heatnet/eval/folder_score.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/train/evaluate.hpp"

namespace heatnet::cli {

void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Score a checkpoint or predicted label maps against ground truth (mIoU day / night / combined)");
  cmd->footer(
      "Either a checkpoint on a Freiburg test layout (--checkpoint F --data DIR/freiburg/test: the\n"
      "authors' test preprocessing at --scale of their geometry, inference-mode batch norm unless\n"
      "--training-mode), or a folder of predictions (--predictions DIR --labels DIR, any protocol).\n"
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
    std::string checkpoint, data, arch, modality, predictions, labels, protocol = "freiburg", condition = "auto", model, markdown, json;
    bool per_class = false, training_mode = false;
    double scale = 1;
  };
  auto a = std::make_shared<Args>();
  auto* checkpoint = cmd->add_option("--checkpoint", a->checkpoint, "Network to score (safetensors)")->type_name("FILE");
  auto* data = cmd->add_option("--data", a->data, "Freiburg test layout (day/ and night/) for --checkpoint")->type_name("DIR");
  cmd->add_option("--arch", a->arch, "Architecture preset, for checkpoints without heatnet metadata")->type_name("PRESET");
  cmd->add_option("--modality", a->modality, "rgb | thermal | rgbt, with --arch")->check(CLI::IsMember({"rgb", "thermal", "rgbt"}));
  cmd->add_option("--scale", a->scale, "Of the authors' test geometry (default 1: 704x320 windows)")->check(CLI::PositiveNumber);
  cmd->add_flag("--training-mode", a->training_mode, "Batch norm and dropout in training mode (the authors' evaluation)");
  auto* predictions = cmd->add_option("--predictions", a->predictions, "Folder of predicted label maps")->type_name("DIR");
  auto* labels = cmd->add_option("--labels", a->labels, "Folder of ground-truth label maps")->type_name("DIR");
  checkpoint->needs(data);
  data->needs(checkpoint);
  predictions->needs(labels);
  labels->needs(predictions);
  checkpoint->excludes(predictions);
  predictions->excludes(checkpoint);
  cmd->add_option("--protocol", a->protocol, "freiburg | mf | mf-mfnet | mf-rtfnet | bdd (default freiburg)")
      ->check(CLI::IsMember(eval::protocol_names()));
  cmd->add_option("--condition", a->condition, "auto | day | night: which split the images belong to (default auto)")
      ->check(CLI::IsMember({"auto", "day", "night"}));
  cmd->add_option("--model", a->model, "Row name in the table (default: predictions, or the checkpoint's name)");
  cmd->add_option("--markdown", a->markdown, "Also write the table (with per-class IoU) as Markdown")->type_name("FILE");
  cmd->add_option("--json", a->json, "Also write the scores as JSON")->type_name("FILE");
  cmd->add_flag("--per-class", a->per_class, "Print per-class IoU too");
  cmd->callback([a] {
    if (a->checkpoint.empty() && a->predictions.empty())
      throw UsageError("eval: give --checkpoint FILE --data DIR, or --predictions DIR --labels DIR");
    eval::Protocol p = eval::protocol_by_name(a->protocol);
    std::vector<eval::ModelRow> rows;
    if (!a->checkpoint.empty()) {
      if (p.name != "freiburg") throw UsageError("eval --checkpoint scores the Freiburg test layout; for MF or BDD run infer and score the folder");
      std::string name = a->model.empty() ? std::filesystem::path(a->checkpoint).stem().string() : a->model;
      rows.push_back(train::evaluate_checkpoint(a->checkpoint, a->data, name, a->scale, a->training_mode, a->arch, a->modality));
      std::printf("%s on %s, protocol %s\n\n", a->checkpoint.c_str(), a->data.c_str(), p.name.c_str());
    } else {
      eval::Condition c = a->condition == "day"     ? eval::Condition::Day
                          : a->condition == "night" ? eval::Condition::Night
                                                    : eval::Condition::Auto;
      eval::FolderScore s = eval::score_prediction_folders(a->predictions, a->labels, p, c);
      rows.push_back(s.row(a->model.empty() ? "predictions" : a->model, p));
      std::printf("%s: %d day + %d night images, protocol %s\n\n", a->labels.c_str(), s.day_images, s.night_images,
                  p.name.c_str());
    }
    std::printf("%s", eval::markdown_table(rows, p, a->per_class).c_str());
    if (!a->markdown.empty()) io::write_atomic(a->markdown, eval::markdown_table(rows, p, true));
    if (!a->json.empty()) io::write_atomic(a->json, eval::json_report(rows, p));
  });
}

}  // namespace heatnet::cli
