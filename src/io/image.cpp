#include "heatnet/io/image.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"

namespace heatnet::io {

Image Image::make(int width, int height, int channels, int bits) {
  Image im;
  im.width = width;
  im.height = height;
  im.channels = channels;
  im.bits = bits;
  if (bits == 16)
    im.u16.assign(im.samples(), 0);
  else
    im.u8.assign(im.samples(), 0);
  return im;
}

namespace {

std::vector<uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open (missing or unreadable)");
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void check(const std::filesystem::path& path, const Image& im, const ImageExpect& e) {
  auto fail = [&](const std::string& what) { throw InputError(path.string() + ": " + what); };
  if (e.bits && im.bits != e.bits)
    fail("wrong bit depth: " + std::to_string(im.bits) + "-bit, expected " + std::to_string(e.bits) + "-bit");
  if (e.channels && im.channels != e.channels)
    fail("wrong channel count: " + std::to_string(im.channels) + ", expected " + std::to_string(e.channels));
  if ((e.width && im.width != e.width) || (e.height && im.height != e.height))
    fail("wrong size: " + std::to_string(im.width) + "x" + std::to_string(im.height) + ", expected " +
         std::to_string(e.width) + "x" + std::to_string(e.height));
}

Image from_mat(const cv::Mat& m, const std::filesystem::path& path) {
  int depth = m.depth();
  if (depth != CV_8U && depth != CV_16U)
    throw InputError(path.string() + ": unsupported sample type (only 8- and 16-bit unsigned images)");
  cv::Mat c = m;  // m is ours (decoded), so converting in place is fine
  if (m.channels() == 3) cv::cvtColor(m, c, cv::COLOR_BGR2RGB);
  else if (m.channels() == 4) cv::cvtColor(m, c, cv::COLOR_BGRA2RGBA);
  else if (m.channels() != 1) throw InputError(path.string() + ": unsupported channel count " + std::to_string(m.channels()));
  Image im = Image::make(c.cols, c.rows, c.channels(), depth == CV_16U ? 16 : 8);
  size_t row = size_t(c.cols) * c.channels() * (im.bits / 8);
  uint8_t* dst = im.bits == 16 ? reinterpret_cast<uint8_t*>(im.u16.data()) : im.u8.data();
  for (int y = 0; y < c.rows; ++y) std::memcpy(dst + y * row, c.ptr(y), row);
  return im;
}

cv::Mat decode(const std::filesystem::path& path, int flags) {
  auto bytes = read_bytes(path);
  if (bytes.empty()) throw InputError(path.string() + ": empty file, not an image");
  cv::Mat m;
  try {
    m = cv::imdecode(bytes, flags);
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.empty()) throw InputError(path.string() + ": not a readable image (corrupt or unknown format)");
  return m;
}

}  // namespace

Image read_image(const std::filesystem::path& path, ImageExpect expect) {
  Image im = from_mat(decode(path, cv::IMREAD_UNCHANGED), path);
  check(path, im, expect);
  return im;
}

Image read_label_png(const std::filesystem::path& path, ImageExpect expect) {
  // IMREAD_GRAYSCALE on a palettised PNG would convert colours to luma; OpenCV's PNG decoder
  // expands palettes, so read the palette indices ourselves when the PNG has a PLTE chunk.
  auto bytes = read_bytes(path);
  bool palettised = bytes.size() > 33 && std::memcmp(bytes.data() + 1, "PNG", 3) == 0 && bytes[25] == 3;
  if (palettised) {
    int bitdepth = bytes[24];
    if (bitdepth != 8) throw InputError(path.string() + ": palettised PNG with " + std::to_string(bitdepth) + "-bit indices (8 expected)");
  }
  Image im = palettised ? Image{} : read_image(path);
  if (palettised) {
    // Decode as colour, then map each colour back to the first palette index that has it.
    cv::Mat rgb = decode(path, cv::IMREAD_COLOR);
    std::vector<std::array<uint8_t, 3>> plte;
    for (size_t i = 8; i + 8 <= bytes.size();) {
      uint32_t len = (uint32_t(bytes[i]) << 24) | (bytes[i + 1] << 16) | (bytes[i + 2] << 8) | bytes[i + 3];
      if (std::memcmp(bytes.data() + i + 4, "PLTE", 4) == 0 && i + 8 + len <= bytes.size()) {
        for (uint32_t k = 0; k + 2 < len; k += 3) plte.push_back({bytes[i + 8 + k], bytes[i + 9 + k], bytes[i + 10 + k]});
        break;
      }
      i += 12 + len;
    }
    if (plte.empty()) throw InputError(path.string() + ": palettised PNG without a palette");
    im = Image::make(rgb.cols, rgb.rows, 1, 8);
    for (int y = 0; y < rgb.rows; ++y)
      for (int x = 0; x < rgb.cols; ++x) {
        auto p = rgb.at<cv::Vec3b>(y, x);  // B, G, R
        int idx = -1;
        for (size_t k = 0; k < plte.size() && idx < 0; ++k)
          if (plte[k][0] == p[2] && plte[k][1] == p[1] && plte[k][2] == p[0]) idx = int(k);
        if (idx < 0) throw InputError(path.string() + ": pixel colour not in the palette");
        im.at8(x, y) = static_cast<uint8_t>(idx);
      }
  }
  ImageExpect e = expect;
  if (!e.bits) e.bits = 8;
  if (!e.channels) e.channels = 1;
  check(path, im, e);
  return im;
}

void write_image(const std::filesystem::path& path, const Image& im) {
  auto ext = path.extension().string();
  bool jpg = ext == ".jpg" || ext == ".jpeg";
  if (ext != ".png" && !jpg) throw InputError(path.string() + ": unsupported image extension (use .png or .jpg)");
  if (im.bits != 8 && im.bits != 16) throw InputError(path.string() + ": only 8- or 16-bit images can be written");
  if (im.channels != 1 && im.channels != 3 && im.channels != 4)
    throw InputError(path.string() + ": cannot write " + std::to_string(im.channels) + " channels");
  if (jpg && (im.bits != 8 || im.channels == 4)) throw InputError(path.string() + ": JPEG takes 8-bit grey or RGB only");
  if (im.samples() != (im.bits == 16 ? im.u16.size() : im.u8.size()))
    throw InputError(path.string() + ": image buffer does not match its size");
  int type = CV_MAKETYPE(im.bits == 16 ? CV_16U : CV_8U, im.channels);
  void* data = im.bits == 16 ? const_cast<uint16_t*>(im.u16.data()) : static_cast<void*>(const_cast<uint8_t*>(im.u8.data()));
  // `out` is re-made when channels swap: converting in place would alter the caller's image.
  cv::Mat m(im.height, im.width, type, data), out = m;
  if (im.channels == 3) out = cv::Mat(), cv::cvtColor(m, out, cv::COLOR_RGB2BGR);
  if (im.channels == 4) out = cv::Mat(), cv::cvtColor(m, out, cv::COLOR_RGBA2BGRA);
  std::vector<uint8_t> buf;
  std::vector<int> params;
  if (jpg) params = {cv::IMWRITE_JPEG_QUALITY, 95};
  else params = {cv::IMWRITE_PNG_COMPRESSION, 1};  // fast: the data sets are large
  if (!cv::imencode(jpg ? ".jpg" : ".png", out, buf, params)) throw InputError(path.string() + ": encoding failed");
  write_atomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace heatnet::io
