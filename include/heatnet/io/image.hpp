#pragma once
// 8- and 16-bit images (grey, RGB, RGBA/RGBT) read and written as PNG (JPEG for 8-bit writes
// to a .jpg path). Channels are kept in file order (R, G, B, A), not OpenCV's B, G, R.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace heatnet::io {

struct Image {
  int width = 0, height = 0, channels = 1, bits = 8;  // bits: 8 or 16
  // Row-major, interleaved; 16-bit samples in host order.
  std::vector<uint8_t> u8;
  std::vector<uint16_t> u16;

  static Image make(int width, int height, int channels, int bits);
  size_t samples() const { return size_t(width) * height * channels; }
  uint8_t& at8(int x, int y, int c = 0) { return u8[(size_t(y) * width + x) * channels + c]; }
  uint16_t& at16(int x, int y, int c = 0) { return u16[(size_t(y) * width + x) * channels + c]; }
  uint8_t at8(int x, int y, int c = 0) const { return u8[(size_t(y) * width + x) * channels + c]; }
  uint16_t at16(int x, int y, int c = 0) const { return u16[(size_t(y) * width + x) * channels + c]; }
};

// What a reader insists on; 0 = anything. A mismatch is an InputError naming the file.
struct ImageExpect {
  int channels = 0;
  int bits = 0;
  int width = 0, height = 0;
};

// Reads as stored (palettised PNGs come back as their indices' RGB expansion by OpenCV; use
// read_label_png for label maps). Throws InputError naming the file if it is missing, not an
// image, or does not match `expect`.
Image read_image(const std::filesystem::path& path, ImageExpect expect = {});

// An 8-bit single-channel label map; a palettised PNG gives its palette indices (recovered from
// the decoded colours: if two palette entries share a colour, the lower index is returned).
Image read_label_png(const std::filesystem::path& path, ImageExpect expect = {});

// Writes atomically; the format follows the extension (.png; .jpg/.jpeg for 8-bit 1/3-channel).
void write_image(const std::filesystem::path& path, const Image& image);

}  // namespace heatnet::io
