#pragma once
// NumPy .npy files (format versions 1, 2 and 3 headers), little-endian, C order. The data sets
// store labels (int64, uint8) and depth (float32) this way; nothing else is needed.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace heatnet::io {

enum class NpyType : uint8_t { U1, I4, I8, F4, F8 };
const char* npy_descr(NpyType t);  // "<f4", "|u1", ...
size_t npy_type_bytes(NpyType t);

// The raw contents of a .npy file: element type, shape and the bytes (little-endian, C order).
struct NpyArray {
  NpyType type = NpyType::F4;
  std::vector<int64_t> shape;
  std::vector<uint8_t> bytes;
  int64_t numel() const;
};

// Reads a file. Throws InputError naming the file for anything malformed: bad magic, an
// unsupported version or dtype, Fortran order, a big-endian dtype, truncated data.
NpyArray read_npy(const std::filesystem::path& path);

// The array converted to T. Float to integer conversion is refused (it would silently truncate);
// integers must fit T (checked, InputError otherwise).
template <class T> std::vector<T> npy_as(const NpyArray& a, const std::filesystem::path& path_for_errors);

// Writes atomically as format version 1.0.
void write_npy(const std::filesystem::path& path, const NpyArray& a);
template <class T> void write_npy(const std::filesystem::path& path, const std::vector<int64_t>& shape, const T* data);

}  // namespace heatnet::io
