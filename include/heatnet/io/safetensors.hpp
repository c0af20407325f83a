#pragma once
// The safetensors format (https://github.com/huggingface/safetensors): an 8-byte little-endian
// header length, a JSON header mapping each name to {dtype, shape, data_offsets} plus an
// optional "__metadata__" string map, then the tensors' bytes, contiguous and in offset order.
// heatnet reads F32, F16, BF16, I64 and I32 (floats convert to float32) and writes F32/I64/I32.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace heatnet::io {

enum class StoredType : uint8_t { F32, F16, BF16, I64, I32, U8 };
const char* stored_type_name(StoredType t);

struct StoredTensor {
  StoredType type = StoredType::F32;
  std::vector<int64_t> shape;
  std::vector<std::byte> bytes;  // little-endian, C order, as in the file

  int64_t numel() const;
  std::vector<float> to_float() const;    // F32/F16/BF16 exactly; integers converted
  std::vector<int64_t> to_int64() const;  // integer types only
  static StoredTensor from_float(std::vector<int64_t> shape, const std::vector<float>& values);
  static StoredTensor from_int64(std::vector<int64_t> shape, const std::vector<int64_t>& values);
};

struct SafetensorsFile {
  std::map<std::string, StoredTensor> tensors;
  std::map<std::string, std::string> metadata;
};

// Throws InputError "<path>: <problem>" for anything malformed: short file, header length
// past the end, invalid JSON, unknown dtype, offsets that do not match the shape, overlap,
// gaps or trailing bytes.
SafetensorsFile read_safetensors(const std::filesystem::path& path);
SafetensorsFile parse_safetensors(const std::vector<std::byte>& file, const std::string& name);

// Written atomically (temporary name, then rename); tensors in name order, header padded
// with spaces to a multiple of 8 bytes so the data is aligned.
void write_safetensors(const std::filesystem::path& path, const SafetensorsFile& file);
std::vector<std::byte> serialize_safetensors(const SafetensorsFile& file);

}  // namespace heatnet::io
