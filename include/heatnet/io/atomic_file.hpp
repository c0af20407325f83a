#pragma once
// Outputs are written to a temporary name beside the target and renamed into place, so a
// crash or a full disk never leaves a half-written file under the real name.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace heatnet::io {

// Calls `write` with a stream on "<path>.tmp-<pid>", then fsyncs and renames it to `path`.
// Throws InputError naming the path if it cannot be written (the temporary is removed).
void write_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);
void write_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace heatnet::io
