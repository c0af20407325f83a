#include <catch2/catch.hpp>
#include <cmath>

#include "heatnet/data/classes.hpp"
#include "heatnet/data/preprocess.hpp"

using namespace heatnet;
using data::Window;

namespace {
data::RgbtFrame frame(int w, int h) {
  data::RgbtFrame f;
  f.rgb = io::Image::make(w, h, 3, 8);
  f.thermal = io::Image::make(w, h, 1, 16);
  f.label.assign(size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      f.rgb.at8(x, y, 0) = uint8_t(x % 256);
      f.rgb.at8(x, y, 1) = 51;
      f.rgb.at8(x, y, 2) = 255;
      f.thermal.at16(x, y) = 23400;
      f.label[size_t(y) * w + x] = x < w / 2 ? 1 : 2;
    }
  return f;
}
}  // namespace

TEST_CASE("normalisation follows the authors' worked numbers") {
  CHECK(data::normalise_thermal(21800) == Approx(-1));
  CHECK(data::normalise_thermal(25000) == Approx(1));
  CHECK(data::normalise_thermal(23400) == Approx(0));
  CHECK(data::normalise_thermal(22600) == Approx(-0.5));
  CHECK(data::normalise_thermal(0) == Approx(-1));      // clipped
  CHECK(data::normalise_thermal(40000) == Approx(1));   // clipped
  CHECK(data::normalise_rgb(0) == Approx(-1));
  CHECK(data::normalise_rgb(255) == Approx(1));
  CHECK(data::normalise_rgb(51) == Approx(-0.6));
}

TEST_CASE("crop windows: test columns 148..852 and train 150..850 of 960x320, random 320x640 inside") {
  data::PreprocessConfig c;
  CHECK(c.test_columns == Window{148, 0, 704, 320});
  CHECK(c.train_columns == Window{150, 0, 700, 320});
  auto f = frame(1920, 650);
  auto t = data::prepare_test(f, c);
  CHECK(t.width == 704);
  CHECK(t.height == 320);
  CHECK(t.thermal[0] == Approx(0));
  CHECK(t.rgb[320 * 704] == Approx(-0.6));       // green plane
  CHECK(t.rgb[2 * 320 * 704] == Approx(1));      // blue plane
  // Column 0 of the crop is resized column 148, i.e. source columns 296..297 (x % 256 = 40.5).
  CHECK(t.rgb[0] == Approx(data::normalise_rgb(40.5)).margin(0.01));
  CHECK(t.label[0] == 1);
  CHECK(t.label[703] == 2);
  for (uint64_t seed = 0; seed < 50; ++seed) {
    auto a = data::draw_augment(c, seed);
    CHECK(a.crop.width == 640);
    CHECK(a.crop.height == 320);
    CHECK(a.crop.x0 >= 150);
    CHECK(a.crop.x0 + 640 <= 850);
    CHECK(a.crop.y0 == 0);
    CHECK(std::abs(a.angle_deg) <= 20);
  }
  CHECK(data::draw_augment(c, 9).crop == data::draw_augment(c, 9).crop);
  auto s = c.scaled(0.25);
  CHECK(s.resize_width == 240);
  CHECK(s.resize_height == 80);
  CHECK(s.test_columns == Window{37, 0, 176, 80});
  CHECK(s.crop_width == 160);
}

TEST_CASE("augmentation: flip mirrors, rotation uses nearest labels and fills with ignore") {
  data::PreprocessConfig c = data::PreprocessConfig{}.scaled(0.25);
  auto f = frame(480, 162);
  data::Augment a;
  a.crop = {c.train_columns.x0, 0, c.crop_width, c.crop_height};
  auto plain = data::prepare_train(f, c, a);
  a.flip = true;
  auto flipped = data::prepare_train(f, c, a);
  CHECK(flipped.rgb[0] == Approx(plain.rgb[plain.width - 1]));
  CHECK(flipped.label[0] == plain.label[plain.width - 1]);
  a.flip = false;
  a.angle_deg = 15;
  auto rot = data::prepare_train(f, c, a);
  int ignore = 0, blended = 0;
  for (auto v : rot.label) ignore += v == data::kIgnore, blended += v != 1 && v != 2 && v != data::kIgnore;
  CHECK(blended == 0);  // nearest: no in-between ids
  CHECK(ignore > 0);
  CHECK(rot.label[size_t(rot.height / 2) * rot.width + rot.width / 2] != data::kIgnore);
  a.angle_deg = 0;
  a.brightness = 1.2;
  auto bright = data::prepare_train(f, c, a);
  CHECK(bright.thermal == plain.thermal);  // jitter leaves thermal alone
  CHECK(bright.rgb[c.crop_width * c.crop_height] != Approx(plain.rgb[c.crop_width * c.crop_height]));
}
