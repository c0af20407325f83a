#include "heatnet/io/npy.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <type_traits>
#include <utility>

#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"

namespace heatnet::io {
static_assert(std::endian::native == std::endian::little, "npy I/O assumes a little-endian host");

const char* npy_descr(NpyType t) {
  switch (t) {
    case NpyType::U1: return "|u1";
    case NpyType::I4: return "<i4";
    case NpyType::I8: return "<i8";
    case NpyType::F4: return "<f4";
    case NpyType::F8: return "<f8";
  }
  return "?";
}

size_t npy_type_bytes(NpyType t) {
  switch (t) {
    case NpyType::U1: return 1;
    case NpyType::I4:
    case NpyType::F4: return 4;
    case NpyType::I8:
    case NpyType::F8: return 8;
  }
  return 0;
}

int64_t NpyArray::numel() const {
  int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

namespace {

[[noreturn]] void bad(const std::filesystem::path& p, const std::string& what) {
  throw InputError(p.string() + ": not a valid .npy file: " + what);
}

// The value of `key` in the header dict, as the raw text up to the next top-level comma.
std::string dict_value(const std::string& h, const std::string& key, const std::filesystem::path& p) {
  auto k = h.find("'" + key + "'");
  if (k == std::string::npos) bad(p, "header has no '" + key + "'");
  auto colon = h.find(':', k);
  if (colon == std::string::npos) bad(p, "header is malformed");
  size_t i = colon + 1;
  while (i < h.size() && h[i] == ' ') ++i;
  if (i < h.size() && h[i] == '(') {
    auto close = h.find(')', i);
    if (close == std::string::npos) bad(p, "shape tuple is not closed");
    return h.substr(i, close - i + 1);
  }
  auto end = h.find_first_of(",}", i);
  return h.substr(i, end - i);
}

NpyType parse_descr(std::string d, const std::filesystem::path& p) {
  auto q1 = d.find_first_of("'\""), q2 = d.find_last_of("'\"");
  if (q1 == std::string::npos || q2 <= q1) bad(p, "descr is not a string");
  d = d.substr(q1 + 1, q2 - q1 - 1);
  if (d == "|u1" || d == "<u1" || d == "u1" || d == "|b1") return NpyType::U1;
  if (d == "<i4") return NpyType::I4;
  if (d == "<i8") return NpyType::I8;
  if (d == "<f4") return NpyType::F4;
  if (d == "<f8") return NpyType::F8;
  if (!d.empty() && d[0] == '>') bad(p, "big-endian dtype '" + d + "' is not supported");
  bad(p, "dtype '" + d + "' is not supported (u1, i4, i8, f4, f8)");
}

std::vector<int64_t> parse_shape(const std::string& s, const std::filesystem::path& p) {
  if (s.empty() || s.front() != '(' || s.back() != ')') bad(p, "shape is not a tuple");
  std::vector<int64_t> shape;
  size_t i = 1;
  while (i + 1 < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == ',')) ++i;
    if (i + 1 >= s.size()) break;
    size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(s.substr(i), &used);
    } catch (...) {
      bad(p, "shape entry is not a number");
    }
    if (v < 0) bad(p, "negative shape entry");
    shape.push_back(v);
    i += used;
  }
  return shape;
}

}  // namespace

NpyArray read_npy(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open (missing or unreadable)");
  char magic[8] = {};
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) bad(path, "bad magic");
  int major = static_cast<uint8_t>(magic[6]);
  uint32_t header_len = 0;
  if (major == 1) {
    uint8_t b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    header_len = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    uint8_t b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    header_len = b[0] | (b[1] << 8) | (b[2] << 16) | (uint32_t(b[3]) << 24);
  } else {
    bad(path, "format version " + std::to_string(major) + " is not supported");
  }
  if (!in || header_len > (1u << 20)) bad(path, "truncated or oversized header");
  std::string header(header_len, '\0');
  in.read(header.data(), header_len);
  if (!in) bad(path, "truncated header");

  NpyArray a;
  a.type = parse_descr(dict_value(header, "descr", path), path);
  auto fortran = dict_value(header, "fortran_order", path);
  if (fortran.find("True") != std::string::npos) bad(path, "Fortran order is not supported");
  a.shape = parse_shape(dict_value(header, "shape", path), path);
  size_t bytes = static_cast<size_t>(a.numel()) * npy_type_bytes(a.type);
  a.bytes.resize(bytes);
  in.read(reinterpret_cast<char*>(a.bytes.data()), static_cast<std::streamsize>(bytes));
  if (static_cast<size_t>(in.gcount()) != bytes)
    bad(path, "truncated data: " + std::to_string(in.gcount()) + " of " + std::to_string(bytes) + " bytes");
  return a;
}

namespace {
template <class S, class T>
void convert(const uint8_t* src, size_t n, std::vector<T>& out, const std::filesystem::path& p) {
  out.resize(n);
  for (size_t i = 0; i < n; ++i) {
    S v;
    std::memcpy(&v, src + i * sizeof(S), sizeof(S));
    if constexpr (std::is_integral_v<S> && std::is_integral_v<T>) {
      if (!std::in_range<T>(v)) throw InputError(p.string() + ": value " + std::to_string(v) + " does not fit the target type");
    }
    out[i] = static_cast<T>(v);
  }
}
}  // namespace

template <class T> std::vector<T> npy_as(const NpyArray& a, const std::filesystem::path& p) {
  std::vector<T> out;
  size_t n = static_cast<size_t>(a.numel());
  bool is_float = a.type == NpyType::F4 || a.type == NpyType::F8;
  if (is_float && std::is_integral_v<T>)
    throw InputError(p.string() + ": holds floating-point data (" + npy_descr(a.type) + "), integers expected");
  switch (a.type) {
    case NpyType::U1: convert<uint8_t>(a.bytes.data(), n, out, p); break;
    case NpyType::I4: convert<int32_t>(a.bytes.data(), n, out, p); break;
    case NpyType::I8: convert<int64_t>(a.bytes.data(), n, out, p); break;
    case NpyType::F4: convert<float>(a.bytes.data(), n, out, p); break;
    case NpyType::F8: convert<double>(a.bytes.data(), n, out, p); break;
  }
  return out;
}

void write_npy(const std::filesystem::path& path, const NpyArray& a) {
  // numpy's own spelling: "()", "(5,)", "(2, 3)".
  std::string shape = "(";
  for (size_t i = 0; i < a.shape.size(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape[i]);
  shape += a.shape.size() == 1 ? ",)" : ")";
  std::string header = std::string("{'descr': '") + npy_descr(a.type) + "', 'fortran_order': False, 'shape': " + shape + ", }";
  // Pad so the data starts on a 64-byte boundary; the header ends with '\n'.
  size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  if (a.bytes.size() != static_cast<size_t>(a.numel()) * npy_type_bytes(a.type))
    throw InputError(path.string() + ": npy data size does not match its shape");
  write_atomic(path, [&](std::ostream& out) {
    out.write("\x93NUMPY\x01\x00", 8);
    uint16_t len = static_cast<uint16_t>(header.size());
    char lb[2] = {char(len & 0xff), char(len >> 8)};
    out.write(lb, 2);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(reinterpret_cast<const char*>(a.bytes.data()), static_cast<std::streamsize>(a.bytes.size()));
  });
}

template <class T> constexpr NpyType npy_type_of();
template <> constexpr NpyType npy_type_of<uint8_t>() { return NpyType::U1; }
template <> constexpr NpyType npy_type_of<int32_t>() { return NpyType::I4; }
template <> constexpr NpyType npy_type_of<int64_t>() { return NpyType::I8; }
template <> constexpr NpyType npy_type_of<float>() { return NpyType::F4; }
template <> constexpr NpyType npy_type_of<double>() { return NpyType::F8; }

template <class T> void write_npy(const std::filesystem::path& path, const std::vector<int64_t>& shape, const T* data) {
  NpyArray a;
  a.type = npy_type_of<T>();
  a.shape = shape;
  a.bytes.resize(static_cast<size_t>(a.numel()) * sizeof(T));
  if (!a.bytes.empty()) std::memcpy(a.bytes.data(), data, a.bytes.size());
  write_npy(path, a);
}

#define HEATNET_NPY_INSTANTIATE(T)                                                     \
  template std::vector<T> npy_as<T>(const NpyArray&, const std::filesystem::path&); \
  template void write_npy<T>(const std::filesystem::path&, const std::vector<int64_t>&, const T*);
HEATNET_NPY_INSTANTIATE(uint8_t)
HEATNET_NPY_INSTANTIATE(int32_t)
HEATNET_NPY_INSTANTIATE(int64_t)
HEATNET_NPY_INSTANTIATE(float)
HEATNET_NPY_INSTANTIATE(double)

}  // namespace heatnet::io
