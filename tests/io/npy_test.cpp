#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>

#include "heatnet/error.hpp"
#include "heatnet/io/npy.hpp"
#include "io/temp_dir.hpp"

using namespace heatnet;

namespace {
void write_raw(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}
// A hand-made file, as numpy would write it (so the reader is not only tested on our writer).
std::string npy_file(int version, const std::string& dict, const std::string& data) {
  std::string h = dict;
  size_t pre = version == 1 ? 10 : 12;
  while ((pre + h.size() + 1) % 64) h += ' ';
  h += '\n';
  std::string s = "\x93NUMPY";
  s += char(version);
  s += '\0';
  if (version == 1) s += std::string{char(h.size() & 0xff), char(h.size() >> 8)};
  else s += std::string{char(h.size() & 0xff), char(h.size() >> 8), 0, 0};
  return s + h + data;
}
}  // namespace

TEST_CASE("npy round trips every supported dtype") {
  test::TempDir tmp("npy");
  std::vector<float> f = {1.5f, -2.f, 0.f, 1e30f, 3.25f, 7.f};
  io::write_npy(tmp.path / "f.npy", {2, 3}, f.data());
  auto a = io::read_npy(tmp.path / "f.npy");
  CHECK(a.type == io::NpyType::F4);
  CHECK(a.shape == std::vector<int64_t>{2, 3});
  CHECK(io::npy_as<float>(a, "f") == f);
  CHECK(io::npy_as<double>(a, "f")[0] == 1.5);

  std::vector<int64_t> l = {0, 13, 5, -1};
  io::write_npy(tmp.path / "l.npy", {4}, l.data());
  auto b = io::read_npy(tmp.path / "l.npy");
  CHECK(b.type == io::NpyType::I8);
  CHECK(b.shape == std::vector<int64_t>{4});
  CHECK(io::npy_as<int64_t>(b, "l") == l);
  CHECK(io::npy_as<int32_t>(b, "l") == std::vector<int32_t>{0, 13, 5, -1});

  std::vector<uint8_t> u = {0, 255, 13};
  io::write_npy(tmp.path / "u.npy", {1, 3, 1}, u.data());
  CHECK(io::npy_as<uint8_t>(io::read_npy(tmp.path / "u.npy"), "u") == u);
  std::vector<int32_t> i4 = {-7, 9};
  io::write_npy(tmp.path / "i.npy", {2}, i4.data());
  CHECK(io::npy_as<int64_t>(io::read_npy(tmp.path / "i.npy"), "i") == std::vector<int64_t>{-7, 9});
  std::vector<double> f8 = {0.125};
  io::write_npy(tmp.path / "d.npy", {1}, f8.data());
  CHECK(io::npy_as<float>(io::read_npy(tmp.path / "d.npy"), "d")[0] == 0.125f);

  // The header is numpy's: 64-byte aligned data, "(2, 3)" shape spelling.
  std::ifstream in(tmp.path / "f.npy", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  CHECK((all.size() - 6 * 4) % 64 == 0);
  CHECK(all.find("'shape': (2, 3)") != std::string::npos);
}

TEST_CASE("npy reads version 2 headers and numpy's own spelling") {
  test::TempDir tmp("npy2");
  int64_t v[3] = {4, 5, 6};
  std::string data(reinterpret_cast<char*>(v), sizeof v);
  write_raw(tmp.path / "v2.npy", npy_file(2, "{'descr': '<i8', 'fortran_order': False, 'shape': (3,), }", data));
  CHECK(io::npy_as<int64_t>(io::read_npy(tmp.path / "v2.npy"), "v2") == std::vector<int64_t>{4, 5, 6});
  write_raw(tmp.path / "v1.npy", npy_file(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (1, 2), }", "\x03\x04"));
  auto a = io::read_npy(tmp.path / "v1.npy");
  CHECK(a.shape == std::vector<int64_t>{1, 2});
  CHECK(io::npy_as<int64_t>(a, "v1") == std::vector<int64_t>{3, 4});
}

TEST_CASE("malformed npy files stop with the file named") {
  test::TempDir tmp("npybad");
  auto fails_with = [&](const std::string& name, const std::string& bytes, const std::string& what) {
    write_raw(tmp.path / name, bytes);
    try {
      io::read_npy(tmp.path / name);
      FAIL("no error for " << name);
    } catch (const InputError& e) {
      std::string msg = e.what();
      CHECK(msg.find(name) != std::string::npos);
      CHECK(msg.find(what) != std::string::npos);
      CHECK(msg.find('\n') == std::string::npos);
    }
  };
  fails_with("magic.npy", "PK\x03\x04 not numpy at all", "bad magic");
  fails_with("trunc.npy", npy_file(1, "{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", "abcd"), "truncated");
  fails_with("big.npy", npy_file(1, "{'descr': '>f4', 'fortran_order': False, 'shape': (1,), }", "abcd"), "big-endian");
  fails_with("fortran.npy", npy_file(1, "{'descr': '<f4', 'fortran_order': True, 'shape': (1,), }", "abcd"), "Fortran");
  fails_with("c8.npy", npy_file(1, "{'descr': '<c8', 'fortran_order': False, 'shape': (1,), }", "abcdefgh"), "not supported");
  fails_with("v9.npy", std::string("\x93NUMPY\x09\x00", 8) + "xx", "version");
  CHECK_THROWS_AS(io::read_npy(tmp.path / "absent.npy"), InputError);

  float f = 1.5f;
  io::write_npy(tmp.path / "float.npy", {1}, &f);
  CHECK_THROWS_WITH(io::npy_as<int64_t>(io::read_npy(tmp.path / "float.npy"), tmp.path / "float.npy"),
                    Catch::Contains("floating-point"));
  int64_t big = 300;
  io::write_npy(tmp.path / "wide.npy", {1}, &big);
  CHECK_THROWS_WITH(io::npy_as<uint8_t>(io::read_npy(tmp.path / "wide.npy"), tmp.path / "wide.npy"),
                    Catch::Contains("does not fit"));
}
