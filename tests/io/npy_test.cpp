#include <cstdint>
#include <cstring>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/io/npy.hpp"
#include "latent/io/raw.hpp"
#include "testing/temp_dir.hpp"

namespace latent::io {
namespace {

using ::latent::testing::list_dir;
using ::latent::testing::message_of;
using ::latent::testing::read_bytes;
using ::latent::testing::write_bytes;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Builds a .npy image by hand (independent of write_npy) from a header dict and raw data bytes.
std::string npy_image(const std::string& dict, std::string_view data, int major = 1) {
  std::string h = dict;
  const std::size_t prefix = major == 1 ? 10 : 12;
  while ((prefix + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  for (std::size_t i = 0; i < (major == 1 ? 2u : 4u); ++i) {
    out += static_cast<char>((h.size() >> (8 * i)) & 0xff);
  }
  return out + h + std::string(data);
}

template <typename T>
std::string bytes_of(std::initializer_list<T> v, bool big_endian = false) {
  std::string s;
  for (T x : v) {
    char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
  }
  return s;
}

TEST(Npy, WriterHeaderIsWhatNumpyExpects) {
  latent::testing::TempDir dir;
  write_npy(dir / "a.npy", std::vector<double>{1.0, 2.0});
  const std::string b = read_bytes(dir / "a.npy");
  // numpy.lib.format: magic, v1.0, header length, dict, padded so that data starts at 64·k.
  ASSERT_GE(b.size(), 64u + 16u);
  EXPECT_EQ(b.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ((b.size() - 16) % 64, 0u);
  EXPECT_THAT(b, HasSubstr("{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }"));
  EXPECT_EQ(b[b.size() - 17], '\n');
}

TEST(Npy, RoundTrip1DAnd2DInF8AndF4) {
  latent::testing::TempDir dir;
  Table t;
  t.add_column("a", {1.0, 0.1, -3.5});
  t.add_column("b", {4.0, 5.0, 1e-300});
  write_npy(dir / "t8.npy", t);
  const Table b8 = read_npy(dir / "t8.npy");
  EXPECT_THAT(b8.names(), ElementsAre("0", "1"));
  EXPECT_THAT(b8.columns[0].values, ElementsAre(1.0, 0.1, -3.5));
  EXPECT_THAT(b8.columns[1].values, ElementsAre(4.0, 5.0, 1e-300));
  write_npy(dir / "t4.npy", t, NpyDtype::f4);
  const Table b4 = read_npy(dir / "t4.npy");
  EXPECT_THAT(b4.columns[0].values,
              ElementsAre(1.0, static_cast<double>(0.1f), -3.5));  // f4 rounding, then widened
  EXPECT_THAT(b4.columns[1].values, ElementsAre(4.0, 5.0, 0.0));   // 1e-300 underflows in f4
  write_npy(dir / "v.npy", std::vector<double>{7.0, 8.0}, NpyDtype::f4);
  const Table v = read_npy(dir / "v.npy");
  ASSERT_EQ(v.cols(), 1u);
  EXPECT_THAT(v.columns[0].values, ElementsAre(7.0, 8.0));
}

TEST(Npy, ReadsVersionsDtypesAndFortranOrder) {
  latent::testing::TempDir dir;
  const std::string shape = "'shape': (2, 2), }";
  write_bytes(dir / "v2.npy", npy_image("{'descr': '<f8', 'fortran_order': False, " + shape,
                                        bytes_of<double>({1, 2, 3, 4}), 2));
  write_bytes(dir / "v3.npy", npy_image("{'descr': '<f8', 'fortran_order': False, " + shape,
                                        bytes_of<double>({1, 2, 3, 4}), 3));
  write_bytes(dir / "be.npy", npy_image("{'descr': '>f8', 'fortran_order': False, " + shape,
                                        bytes_of<double>({1, 2, 3, 4}, true)));
  write_bytes(dir / "i4.npy", npy_image("{'descr': '<i4', 'fortran_order': False, " + shape,
                                        bytes_of<std::int32_t>({1, 2, 3, 4})));
  write_bytes(dir / "i8.npy", npy_image("{'descr': '<i8', 'fortran_order': False, " + shape,
                                        bytes_of<std::int64_t>({1, 2, 3, 4})));
  // Fortran order stores column 0 first: [[1, 2], [3, 4]] is 1, 3, 2, 4.
  write_bytes(dir / "f.npy", npy_image("{'descr': '<f8', 'fortran_order': True, " + shape,
                                       bytes_of<double>({1, 3, 2, 4})));
  for (const char* name : {"v2.npy", "v3.npy", "be.npy", "i4.npy", "i8.npy", "f.npy"}) {
    const Table t = read_npy(dir / name);
    ASSERT_EQ(t.cols(), 2u) << name;
    EXPECT_THAT(t.columns[0].values, ElementsAre(1.0, 3.0)) << name;
    EXPECT_THAT(t.columns[1].values, ElementsAre(2.0, 4.0)) << name;
  }
}

TEST(Npy, BadFilesAreClearErrors) {
  latent::testing::TempDir dir;
  write_bytes(dir / "magic.npy", "PK\x03\x04 not numpy at all");
  EXPECT_THAT(message_of<IoError>([&] { read_npy(dir / "magic.npy"); }), HasSubstr("magic"));
  write_bytes(dir / "hdr.npy",
              npy_image("{'fortran_order': False, 'shape': (2,), }", bytes_of<double>({1, 2})));
  EXPECT_THAT(message_of<IoError>([&] { read_npy(dir / "hdr.npy"); }), HasSubstr("descr"));
  write_bytes(dir / "dtype.npy", npy_image("{'descr': '<c16', 'fortran_order': False, "
                                           "'shape': (1,), }",
                                           std::string(16, '\0')));
  EXPECT_THAT(message_of<IoError>([&] { read_npy(dir / "dtype.npy"); }),
              HasSubstr("dtype '<c16' is not supported"));
  write_bytes(dir / "short.npy", npy_image("{'descr': '<f8', 'fortran_order': False, "
                                           "'shape': (3,), }",
                                           bytes_of<double>({1, 2})));
  EXPECT_THAT(message_of<IoError>([&] { read_npy(dir / "short.npy"); }),
              HasSubstr("truncated or corrupt"));
  write_bytes(dir / "3d.npy", npy_image("{'descr': '<f8', 'fortran_order': False, "
                                        "'shape': (1, 1, 1), }",
                                        bytes_of<double>({1})));
  EXPECT_THAT(message_of<IoError>([&] { read_npy(dir / "3d.npy"); }),
              HasSubstr("expected a 1-D or 2-D array"));
  write_bytes(dir / "huge.npy", npy_image("{'descr': '<f8', 'fortran_order': False, "
                                          "'shape': (999999999999999, 999999999999999), }",
                                          bytes_of<double>({1})));
  EXPECT_THROW(read_npy(dir / "huge.npy"), IoError);
  std::string cut = npy_image("{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", "");
  write_bytes(dir / "cut.npy", cut.substr(0, 30));
  EXPECT_THAT(message_of<IoError>([&] { read_npy(dir / "cut.npy"); }),
              HasSubstr("header longer than the file"));
}

TEST(Npy, WriterFailureLeavesNothing) {
  latent::testing::TempDir dir;
  EXPECT_THROW(write_npy(dir / "nodir" / "a.npy", std::vector<double>{1.0}), IoError);
  EXPECT_THROW(write_npy(dir / "b.npy", Table{}), InvalidArgument);
  EXPECT_TRUE(list_dir(dir.path()).empty());
}

TEST(Raw, Float32AndFloat64Interleaved) {
  latent::testing::TempDir dir;
  write_bytes(dir / "a.f64", bytes_of<double>({1, 2, 3, 4, 5, 6}));
  const Table t = read_raw(dir / "a.f64", RawOptions{RawDtype::f64, 3});
  ASSERT_EQ(t.cols(), 3u);
  EXPECT_THAT(t.columns[0].values, ElementsAre(1.0, 4.0));
  EXPECT_THAT(t.columns[2].values, ElementsAre(3.0, 6.0));
  write_bytes(dir / "a.f32", bytes_of<float>({0.5f, 1.5f}));
  EXPECT_THAT(read_raw(dir / "a.f32", RawOptions{RawDtype::f32, 1}).columns[0].values,
              ElementsAre(0.5, 1.5));
}

TEST(Raw, SizeMismatchAndEmptyAreErrors) {
  latent::testing::TempDir dir;
  write_bytes(dir / "a.bin", bytes_of<double>({1, 2, 3}));
  const std::string msg = message_of<IoError>([&] {
    read_raw(dir / "a.bin", RawOptions{RawDtype::f64, 2});
  });
  EXPECT_THAT(msg, HasSubstr("24 bytes, not a multiple of 16"));
  write_bytes(dir / "odd.bin", "abcde");
  EXPECT_THROW(read_raw(dir / "odd.bin", RawOptions{RawDtype::f32, 1}), IoError);
  write_bytes(dir / "empty.bin", "");
  EXPECT_THROW(read_raw(dir / "empty.bin", RawOptions{}), IoError);
  EXPECT_THROW(read_raw(dir / "a.bin", RawOptions{RawDtype::f64, 0}), InvalidArgument);
}

}  // namespace
}  // namespace latent::io
