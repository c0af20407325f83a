#pragma once
// Checkpoints as safetensors files. Loading accepts the prefixes other tools add to the same
// names: DataParallel's "module.", and the authors' "trgb_segnet." (the RGB-T segmentation
// network) and "critics.0." (the discriminator); F16/BF16 weights convert to float32 and
// I64/I32 buffers to the model's integer type.
#include <filesystem>
#include <map>
#include <string>

#include "heatnet/nn/module.hpp"

namespace heatnet::nn {

// Writes every parameter and buffer (float32, integer buffers as I64) atomically.
void save_checkpoint(Module& module, const std::filesystem::path& path,
                     const std::map<std::string, std::string>& metadata = {});

// Reads a safetensors file into a StateDict of device tensors, converted to the dtypes the
// module holds under the same (prefix-stripped) names. A non-empty `part` keeps only the
// entries under that prefix (after an optional "module."), e.g. "trgb_segnet." or
// "critics.0." of the authors' checkpoints, which hold both networks in one file.
StateDict read_checkpoint(const std::filesystem::path& path, Module& module, const std::string& part = "");

// read_checkpoint + load_state_dict; strict by default (one error lists every problem).
Module::LoadReport load_checkpoint(Module& module, const std::filesystem::path& path, bool strict = true,
                                   const std::string& part = "");

// The one strict load of a network's weights (inference, pseudo-labelling, evaluation, a
// training run's initial weights and its resume): every parameter and buffer present and
// shaped as the module's; a discriminator stored alongside ("critics.", the authors' files)
// is ignored. A missing file or a mismatch is one InputError naming the file, `arch` and the
// first key of each kind of problem.
void load_weights(Module& module, const std::filesystem::path& path, const std::string& arch);

// The name a checkpoint key maps to for a module holding `names`: the key itself if known,
// else the key without one of the accepted prefixes.
std::string strip_known_prefix(const std::string& key, const std::map<std::string, bool>& names);

}  // namespace heatnet::nn
