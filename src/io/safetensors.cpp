#include "heatnet/io/safetensors.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"

namespace heatnet::io {

static_assert(std::endian::native == std::endian::little, "safetensors I/O assumes a little-endian host");

namespace {

constexpr uint64_t kMaxHeader = 100ull << 20;  // the reference implementation's limit

size_t type_bytes(StoredType t) {
  switch (t) {
    case StoredType::F32: case StoredType::I32: return 4;
    case StoredType::F16: case StoredType::BF16: return 2;
    case StoredType::I64: return 8;
    case StoredType::U8: return 1;
  }
  return 0;
}

bool parse_type(const std::string& s, StoredType& t) {
  static const std::pair<const char*, StoredType> names[] = {
      {"F32", StoredType::F32}, {"F16", StoredType::F16}, {"BF16", StoredType::BF16},
      {"I64", StoredType::I64}, {"I32", StoredType::I32}, {"U8", StoredType::U8}};
  for (auto& [n, v] : names)
    if (s == n) return t = v, true;
  return false;
}

float half_to_float(uint16_t h) {
  uint32_t sign = (h & 0x8000u) << 16, exp = (h >> 10) & 0x1f, mant = h & 0x3ff;
  if (exp == 0) {  // zero or subnormal: value = mant * 2^-24
    float v = std::ldexp(static_cast<float>(mant), -24);
    return sign ? -v : v;
  }
  if (exp == 31) return std::bit_cast<float>(sign | 0x7f800000u | (mant << 13));  // inf / NaN
  return std::bit_cast<float>(sign | ((exp + 112) << 23) | (mant << 13));
}

template <class T>
T load(const std::byte* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

}  // namespace

const char* stored_type_name(StoredType t) {
  switch (t) {
    case StoredType::F32: return "F32";
    case StoredType::F16: return "F16";
    case StoredType::BF16: return "BF16";
    case StoredType::I64: return "I64";
    case StoredType::I32: return "I32";
    case StoredType::U8: return "U8";
  }
  return "?";
}

int64_t StoredTensor::numel() const {
  // A zero anywhere first: [huge, huge, 0] is empty and must not overflow on the way.
  for (int64_t d : shape)
    if (d == 0) return 0;
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::vector<float> StoredTensor::to_float() const {
  size_t n = static_cast<size_t>(numel());
  std::vector<float> out(n);
  const std::byte* p = bytes.data();
  for (size_t i = 0; i < n; ++i) {
    switch (type) {
      case StoredType::F32: out[i] = load<float>(p + 4 * i); break;
      case StoredType::F16: out[i] = half_to_float(load<uint16_t>(p + 2 * i)); break;
      case StoredType::BF16: out[i] = std::bit_cast<float>(uint32_t(load<uint16_t>(p + 2 * i)) << 16); break;
      case StoredType::I64: out[i] = static_cast<float>(load<int64_t>(p + 8 * i)); break;
      case StoredType::I32: out[i] = static_cast<float>(load<int32_t>(p + 4 * i)); break;
      case StoredType::U8: out[i] = static_cast<float>(load<uint8_t>(p + i)); break;
    }
  }
  return out;
}

std::vector<int64_t> StoredTensor::to_int64() const {
  size_t n = static_cast<size_t>(numel());
  std::vector<int64_t> out(n);
  for (size_t i = 0; i < n; ++i) {
    switch (type) {
      case StoredType::I64: out[i] = load<int64_t>(bytes.data() + 8 * i); break;
      case StoredType::I32: out[i] = load<int32_t>(bytes.data() + 4 * i); break;
      case StoredType::U8: out[i] = load<uint8_t>(bytes.data() + i); break;
      default: throw Error(std::string("to_int64 of a ") + stored_type_name(type) + " tensor");
    }
  }
  return out;
}

StoredTensor StoredTensor::from_float(std::vector<int64_t> shape, const std::vector<float>& values) {
  StoredTensor t;
  t.type = StoredType::F32;
  t.shape = std::move(shape);
  if (static_cast<int64_t>(values.size()) != t.numel()) throw Error("StoredTensor::from_float: value count does not match shape");
  t.bytes.resize(values.size() * 4);
  // memcpy with a null pointer is undefined even for 0 bytes (an empty tensor's vectors).
  if (!values.empty()) std::memcpy(t.bytes.data(), values.data(), t.bytes.size());
  return t;
}

StoredTensor StoredTensor::from_int64(std::vector<int64_t> shape, const std::vector<int64_t>& values) {
  StoredTensor t;
  t.type = StoredType::I64;
  t.shape = std::move(shape);
  if (static_cast<int64_t>(values.size()) != t.numel()) throw Error("StoredTensor::from_int64: value count does not match shape");
  t.bytes.resize(values.size() * 8);
  if (!values.empty()) std::memcpy(t.bytes.data(), values.data(), t.bytes.size());
  return t;
}

SafetensorsFile parse_safetensors(const std::vector<std::byte>& file, const std::string& name) {
  auto fail = [&](const std::string& what) -> void { throw InputError(name + ": " + what); };
  if (file.size() < 8) fail("not a safetensors file (shorter than its 8-byte header length)");
  uint64_t header_len = load<uint64_t>(file.data());
  if (header_len > kMaxHeader) fail("header length " + std::to_string(header_len) + " is not plausible");
  if (8 + header_len > file.size())
    fail("header length " + std::to_string(header_len) + " runs past the end of the " +
         std::to_string(file.size()) + "-byte file");
  std::string header(reinterpret_cast<const char*>(file.data() + 8), header_len);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(header);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("header is not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) fail("header is not a JSON object");
  const std::byte* data = file.data() + 8 + header_len;
  uint64_t data_len = file.size() - 8 - header_len;
  SafetensorsFile out;
  struct Range {
    uint64_t begin, end;
    std::string key;
    bool operator<(const Range& o) const { return begin != o.begin ? begin < o.begin : end < o.end; }
  };
  std::vector<Range> ranges;
  for (auto& [key, value] : j.items()) {
    if (key == "__metadata__") {
      if (!value.is_object()) fail("__metadata__ is not an object");
      for (auto& [mk, mv] : value.items()) {
        if (!mv.is_string()) fail("__metadata__ value for '" + mk + "' is not a string");
        out.metadata[mk] = mv.get<std::string>();
      }
      continue;
    }
    std::string what = "tensor '" + key + "'";
    if (!value.is_object() || !value.contains("dtype") || !value.contains("shape") || !value.contains("data_offsets"))
      fail(what + " lacks dtype, shape or data_offsets");
    StoredTensor t;
    if (!value["dtype"].is_string() || !parse_type(value["dtype"].get<std::string>(), t.type))
      fail(what + " has unsupported dtype " + value["dtype"].dump() + " (heatnet reads F32, F16, BF16, I64, I32, U8)");
    const auto& shape = value["shape"];
    const auto& offsets = value["data_offsets"];
    if (!shape.is_array()) fail(what + " shape is not an array");
    // Element count checked against the data as it grows: a huge shape must not overflow.
    uint64_t count = 1;
    for (const auto& d : shape) {
      if (!d.is_number_integer() || d.get<int64_t>() < 0) fail(what + " has a bad dimension " + d.dump());
      uint64_t dim = static_cast<uint64_t>(d.get<int64_t>());
      if (dim != 0 && count > data_len / dim) count = data_len + 1;  // more elements than bytes
      else count *= dim;
      t.shape.push_back(d.get<int64_t>());
    }
    if (count > data_len && count != 0)
      fail(what + " has shape " + shape.dump() + ", more elements than the " + std::to_string(data_len) +
           "-byte data holds");
    if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() || !offsets[1].is_number_unsigned())
      fail(what + " data_offsets is not [begin, end]");
    uint64_t begin = offsets[0].get<uint64_t>(), end = offsets[1].get<uint64_t>();
    uint64_t expect = static_cast<uint64_t>(t.numel()) * type_bytes(t.type);
    if (end < begin || end > data_len)
      fail(what + " data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) + "] outside the " +
           std::to_string(data_len) + "-byte data");
    if (end - begin != expect)
      fail(what + " holds " + std::to_string(end - begin) + " bytes but its shape and dtype need " + std::to_string(expect));
    t.bytes.assign(data + begin, data + end);
    ranges.push_back({begin, end, key});
    out.tensors.emplace(key, std::move(t));
  }
  std::sort(ranges.begin(), ranges.end());
  uint64_t at = 0;
  const std::string* previous = nullptr;
  for (const Range& r : ranges) {
    if (r.begin < at)
      fail("tensor '" + r.key + "' data_offsets [" + std::to_string(r.begin) + ", " + std::to_string(r.end) +
           "] overlap tensor '" + *previous + "' (ending at " + std::to_string(at) + ")");
    if (r.begin > at)
      fail("gap in the data before tensor '" + r.key + "' (bytes " + std::to_string(at) + " to " + std::to_string(r.begin) +
           " belong to no tensor)");
    at = r.end;
    previous = &r.key;
  }
  if (at != data_len)
    fail(std::to_string(data_len - at) + " trailing bytes after the last tensor" +
         (previous ? " ('" + *previous + "')" : std::string()));
  return out;
}

SafetensorsFile read_safetensors(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::vector<char> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(buf.size());
  if (!buf.empty()) std::memcpy(bytes.data(), buf.data(), buf.size());
  return parse_safetensors(bytes, path.string());
}

std::vector<std::byte> serialize_safetensors(const SafetensorsFile& file) {
  nlohmann::ordered_json header = nlohmann::ordered_json::object();
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  uint64_t offset = 0;
  for (const auto& [name, t] : file.tensors) {
    if (static_cast<uint64_t>(t.numel()) * type_bytes(t.type) != t.bytes.size())
      throw Error("write_safetensors: tensor '" + name + "' has bytes that do not match its shape");
    header[name] = {{"dtype", stored_type_name(t.type)}, {"shape", t.shape}, {"data_offsets", {offset, offset + t.bytes.size()}}};
    offset += t.bytes.size();
  }
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');
  std::vector<std::byte> out(8 + text.size() + offset);
  uint64_t len = text.size();
  std::memcpy(out.data(), &len, 8);
  std::memcpy(out.data() + 8, text.data(), text.size());
  std::byte* p = out.data() + 8 + text.size();
  for (const auto& [name, t] : file.tensors) {
    if (!t.bytes.empty()) std::memcpy(p, t.bytes.data(), t.bytes.size());
    p += t.bytes.size();
  }
  return out;
}

void write_safetensors(const std::filesystem::path& path, const SafetensorsFile& file) {
  auto bytes = serialize_safetensors(file);
  write_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace heatnet::io
