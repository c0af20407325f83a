#pragma once
// A minimal palettised PNG writer (stored deflate blocks), as PIL writes Vistas/BDD-style label
// maps; OpenCV cannot write palettes, and the readers must handle them.
#include <cstdint>
#include <string>
#include <vector>

namespace heatnet::test {
namespace palette_detail {
inline uint32_t crc32(const std::string& s) {
  uint32_t c = 0xffffffffu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1)));
  }
  return c ^ 0xffffffffu;
}
inline std::string be32(uint32_t v) { return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; }
inline std::string chunk(const std::string& type, const std::string& data) { return be32(uint32_t(data.size())) + type + data + be32(crc32(type + data)); }
}  // namespace palette_detail

inline std::string palette_png(int w, int h, const std::vector<uint8_t>& idx, int colours) {
  using namespace palette_detail;
  std::string raw;
  for (int y = 0; y < h; ++y) {
    raw += '\0';
    for (int x = 0; x < w; ++x) raw += char(idx[size_t(y) * w + x]);
  }
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  std::string z = "\x78\x01";
  z += '\x01';
  z += char(raw.size() & 0xff);
  z += char(raw.size() >> 8);
  z += char(~raw.size() & 0xff);
  z += char((~raw.size() >> 8) & 0xff);
  z += raw + be32((b << 16) | a);
  std::string plte;
  for (int i = 0; i < colours; ++i) plte += std::string{char(i * 7), char(255 - i), char(i * 3)};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", be32(w) + be32(h) + std::string{8, 3, 0, 0, 0}) + chunk("PLTE", plte) +
         chunk("IDAT", z) + chunk("IEND", "");
}

}  // namespace heatnet::test
