#include <array>
#include <catch2/catch.hpp>
#include <fstream>

#include "heatnet/error.hpp"
#include "heatnet/io/image.hpp"
#include "io/palette_png.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;

namespace {
io::Image pattern(int w, int h, int c, int bits) {
  auto im = io::Image::make(w, h, c, bits);
  for (size_t i = 0; i < im.samples(); ++i) {
    if (bits == 16) im.u16[i] = uint16_t(21800 + i * 37);
    else im.u8[i] = uint8_t(i * 13 + 1);
  }
  return im;
}

}  // namespace

TEST_CASE("PNG round trips 8- and 16-bit grey, RGB and 4-channel images") {
  test::TempDir tmp("png");
  for (int bits : {8, 16})
    for (int c : {1, 3, 4}) {
      auto im = pattern(7, 5, c, bits);
      auto path = tmp.path / ("im" + std::to_string(bits) + "_" + std::to_string(c) + ".png");
      io::write_image(path, im);
      auto back = io::read_image(path, {c, bits, 7, 5});
      CHECK(back.u8 == im.u8);
      CHECK(back.u16 == im.u16);
    }
  // Channel order is R,G,B(,A) in memory and in the file (not OpenCV's B,G,R).
  auto im = io::Image::make(1, 1, 4, 8);
  im.u8 = {10, 20, 30, 40};
  io::write_image(tmp.path / "rgba.png", im);
  std::ifstream f(tmp.path / "rgba.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  CHECK(uint8_t(bytes[25]) == 6);  // PNG colour type RGBA
  CHECK(io::read_image(tmp.path / "rgba.png").u8 == std::vector<uint8_t>{10, 20, 30, 40});
  // JPEG for 8-bit RGB, lossy but close.
  auto rgb = io::Image::make(16, 16, 3, 8);
  for (auto& v : rgb.u8) v = 128;
  io::write_image(tmp.path / "x.jpg", rgb);
  auto j = io::read_image(tmp.path / "x.jpg", {3, 8});
  CHECK(std::abs(int(j.u8[100]) - 128) <= 2);
  CHECK_THROWS_AS(io::write_image(tmp.path / "x16.jpg", pattern(4, 4, 1, 16)), InputError);
  CHECK_FALSE(std::filesystem::exists(tmp.path / "x16.jpg"));
}

TEST_CASE("palettised label PNGs give their palette indices") {
  test::TempDir tmp("pal");
  std::vector<uint8_t> idx = {0, 1, 2, 13, 65, 3, 3, 0};
  std::string png = test::palette_png(4, 2, idx, 66);
  std::ofstream(tmp.path / "lab.png", std::ios::binary).write(png.data(), std::streamsize(png.size()));
  auto lab = io::read_label_png(tmp.path / "lab.png", {1, 8, 4, 2});
  CHECK(lab.u8 == idx);
  // A plain 8-bit grey label map reads as is.
  auto grey = pattern(3, 3, 1, 8);
  io::write_image(tmp.path / "grey.png", grey);
  CHECK(io::read_label_png(tmp.path / "grey.png").u8 == grey.u8);
}

TEST_CASE("bad images stop with one line naming the file and the problem") {
  test::TempDir tmp("pngbad");
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  std::ofstream(tmp.path / "text.png") << "this is not an image";
  auto m = message([&] { io::read_image(tmp.path / "text.png"); });
  CHECK(m.find("text.png") != std::string::npos);
  CHECK(m.find("not a readable image") != std::string::npos);
  m = message([&] { io::read_image(tmp.path / "nothere.png"); });
  CHECK(m.find("nothere.png: cannot open") != std::string::npos);
  io::write_image(tmp.path / "t16.png", pattern(4, 3, 1, 16));
  m = message([&] { io::read_image(tmp.path / "t16.png", {1, 8}); });
  CHECK(m.find("t16.png: wrong bit depth: 16-bit, expected 8-bit") != std::string::npos);
  m = message([&] { io::read_image(tmp.path / "t16.png", {3, 16}); });
  CHECK(m.find("wrong channel count") != std::string::npos);
  m = message([&] { io::read_image(tmp.path / "t16.png", {1, 16, 5, 3}); });
  CHECK(m.find("wrong size: 4x3, expected 5x3") != std::string::npos);
  m = message([&] { io::read_label_png(tmp.path / "t16.png"); });
  CHECK(m.find("wrong bit depth") != std::string::npos);
  CHECK(m.find('\n') == std::string::npos);
}
