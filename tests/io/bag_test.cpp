// ROS bags (docs/data.md "ROS bags"): values and stamps round-trip exactly from bags written by the
// real ROS 1 writer (rosbag) and by an independent ROS 2 writer (sqlite3 + CDR in Python); the
// decoders on hand-laid bytes with asserted offsets; every corrupt bag a clear error.
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/io/bag.hpp"
#include "latent/io/series_reader.hpp"
#include "testing/messages.hpp"
#include "testing/ros_bags.hpp"
#include "testing/temp_dir.hpp"

namespace latent::io {
namespace {

using ::testing::HasSubstr;
using testing::message_of;
namespace fs = std::filesystem;

constexpr int kMessages = 600;

struct Expected {
  std::vector<std::int64_t> stamp_ns;
  std::vector<std::vector<double>> rows;
};

Expected read_expected(const fs::path& p) {
  Expected e;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::size_t b = 0;
    bool first = true;
    while (b <= line.size()) {
      std::size_t c = line.find(',', b);
      if (c == std::string::npos) c = line.size();
      const char* s = line.data() + b;
      const char* t = line.data() + c;
      if (first) {
        std::int64_t v = 0;
        std::from_chars(s, t, v);
        e.stamp_ns.push_back(v);
        first = false;
      } else {
        double v = 0;
        std::from_chars(s, t, v);  // %.17g reads back to the same double
        row.push_back(v);
      }
      b = c + 1;
    }
    e.rows.push_back(row);
  }
  return e;
}

class BagTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    error_ = new std::string(testing::write_test_bags(dir_->path(), 11, kMessages));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete error_;
  }
  void SetUp() override { ASSERT_EQ(*error_, "") << "cannot write the test bags"; }
  static fs::path file(const std::string& name) { return dir_->path() / name; }

  // The table matches the script's expected rows: every value and every stamp exactly.
  static void expect_exact(const BagRead& r, const std::string& expected_csv,
                           std::size_t first_rows = 0) {
    Expected e = read_expected(file(expected_csv));
    if (first_rows) {
      e.rows.resize(first_rows);
      e.stamp_ns.resize(first_rows);
    }
    ASSERT_EQ(r.table.rows(), e.rows.size());
    ASSERT_EQ(r.table.cols(), e.rows[0].size());
    EXPECT_EQ(r.start_stamp_ns, e.stamp_ns[0]);
    for (std::size_t i = 0; i < e.rows.size(); ++i) {
      // t_i − t_0 to the nanosecond: the integer difference survives the conversion to seconds.
      ASSERT_EQ(std::llround(r.table.time.values[i] * 1e9), e.stamp_ns[i] - e.stamp_ns[0])
          << "row " << i;
      for (std::size_t c = 0; c < e.rows[i].size(); ++c)
        ASSERT_EQ(r.table.columns[c].values[i], e.rows[i][c]) << "row " << i << " column " << c;
    }
  }

  static testing::TempDir* dir_;
  static std::string* error_;
};
testing::TempDir* BagTest::dir_ = nullptr;
std::string* BagTest::error_ = nullptr;

TEST_F(BagTest, Ros1ImuRoundTripsExactlyForEveryChunkCompression) {
  for (const char* comp : {"none", "bz2", "lz4"}) {
    SCOPED_TRACE(comp);
    const fs::path p = file(std::string("imu_") + comp + ".bag");
    EXPECT_EQ(detect_bag(p), BagKind::ros1);
    const BagRead r = read_bag(p);  // default: the only sensor_msgs/Imu topic
    EXPECT_EQ(r.topic, "/imu");
    EXPECT_EQ(r.type, "sensor_msgs/Imu");
    EXPECT_EQ(r.stamp_source, "header");
    EXPECT_EQ(r.table.names(), (std::vector<std::string>{"gyro_x", "gyro_y", "gyro_z", "accel_x",
                                                         "accel_y", "accel_z"}));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(r.table.columns[c].unit, "rad/s");
    for (int c = 3; c < 6; ++c) EXPECT_EQ(r.table.columns[c].unit, "m/s^2");
    expect_exact(r, "imu_expected.csv");
  }
}

TEST_F(BagTest, Ros1OtherTypesRoundTrip) {
  const BagRead mag = read_bag(file("imu_lz4.bag"), {"/mag"});
  EXPECT_EQ(mag.table.names(), (std::vector<std::string>{"mag_x", "mag_y", "mag_z"}));
  EXPECT_EQ(mag.table.columns[0].unit, "T");
  expect_exact(mag, "mag_expected.csv");
  expect_exact(read_bag(file("imu_bz2.bag"), {"/v3"}), "v3_expected.csv");
  // std_msgs/Float64 has no header: the record (receive) time is its stamp.
  const BagRead f = read_bag(file("imu_none.bag"), {"/f64"});
  EXPECT_EQ(f.stamp_source, "receive");
  EXPECT_EQ(f.table.names(), std::vector<std::string>{"data"});
  expect_exact(f, "f64_expected.csv");
}

TEST_F(BagTest, Ros1TopicsComeFromTheIndexAndFromAScanAlike) {
  const auto topics = list_bag_topics(file("imu_lz4.bag"));
  auto count = [&](const std::vector<BagTopic>& ts, const std::string& name) {
    for (const auto& t : ts)
      if (t.name == name) return static_cast<long long>(t.count);
    return -1LL;
  };
  EXPECT_EQ(topics.size(), 5u);
  EXPECT_EQ(count(topics, "/imu"), kMessages);
  EXPECT_EQ(count(topics, "/mag"), kMessages / 2);
  EXPECT_EQ(count(topics, "/v3"), 40);
  EXPECT_EQ(count(topics, "/f64"), 30);
  EXPECT_EQ(count(topics, "/note"), 3);
  // Without an index (index_pos = 0, as a recorder that was killed leaves it) the chunks are
  // scanned: same topics, same values.
  std::string bytes = testing::read_bytes(file("imu_none.bag"));
  const auto p = bytes.find("index_pos=");
  ASSERT_NE(p, std::string::npos);
  std::memset(bytes.data() + p + 10, 0, 8);
  const MemorySource mem({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                         "unindexed.bag");
  const auto scanned = list_ros1_topics(mem);
  EXPECT_EQ(scanned.size(), 5u);
  for (const auto& t : topics) EXPECT_EQ(count(scanned, t.name), count(topics, t.name)) << t.name;
  expect_exact(read_ros1_bag(mem), "imu_expected.csv");
}

TEST_F(BagTest, Ros2Db3AndBagDirectoryRoundTripExactly) {
  EXPECT_EQ(detect_bag(file("imu.db3")), BagKind::ros2_sqlite);
  const BagRead r = read_bag(file("imu.db3"));
  EXPECT_EQ(r.type, "sensor_msgs/msg/Imu");
  EXPECT_EQ(r.table.columns[0].unit, "rad/s");
  expect_exact(r, "imu_expected.csv");
  expect_exact(read_bag(file("imu.db3"), {"/mag"}), "mag_expected.csv");
  expect_exact(read_bag(file("imu.db3"), {"/v3"}), "v3_expected.csv");
  const BagRead f = read_bag(file("imu.db3"), {"/f64"});
  EXPECT_EQ(f.stamp_source, "receive");
  expect_exact(f, "f64_expected.csv");
  // Big-endian CDR.
  expect_exact(read_bag(file("two_imu.db3"), {"/imu_be"}), "imu_expected.csv", 20);
  // The directory `ros2 bag record` writes: metadata.yaml and its two .db3 files, in order.
  EXPECT_EQ(detect_bag(file("bagdir")), BagKind::ros2_dir);
  expect_exact(read_bag(file("bagdir")), "imu_expected.csv");
}

TEST_F(BagTest, LoadSeriesTakesTheStampsAsTimeColumn) {
  SeriesReadOptions o;  // no rate, no time column: the stamps are the time column
  o.csv.columns = "accel_z,gyro_x";
  const SeriesFile f = load_series(file("imu_lz4.bag"), o);
  EXPECT_EQ(f.format, FileFormat::ros1_bag);
  ASSERT_EQ(f.series.size(), 2u);
  EXPECT_EQ(f.series[0].name, "accel_z");
  EXPECT_EQ(f.series[0].unit, "m/s^2");
  EXPECT_EQ(f.series[1].unit, "rad/s");
  ASSERT_TRUE(f.rate.has_value());
  ASSERT_TRUE(f.bag.has_value());
  EXPECT_EQ(f.bag->topic, "/imu");
  // 5 ms stamps with ±20 µs jitter: 200 Hz within the jitter over the span.
  EXPECT_NEAR(f.series[0].rate_hz, 200.0, 200.0 * 40e-6 / (kMessages * 5e-3) * 2);
  EXPECT_EQ(f.rate->gap_count, 0u);
  const Expected e = read_expected(file("imu_expected.csv"));
  EXPECT_EQ(f.series[0].samples[7], e.rows[7][5]);
  // --rate overrides, with the mismatch warning.
  o.rate_hz = 100;
  const SeriesFile g = load_series(file("imu.db3"), o);
  EXPECT_EQ(g.format, FileFormat::ros2_bag);
  EXPECT_EQ(g.series[0].rate_hz, 100.0);
  ASSERT_FALSE(g.warnings.empty());
  EXPECT_THAT(g.warnings.back(), HasSubstr("using the given rate"));
  o.csv.time_column = "t";
  EXPECT_THAT(message_of<InvalidArgument>([&] { load_series(file("imu.db3"), o); }),
              HasSubstr("is a bag, whose time column is the message stamps"));
}

TEST_F(BagTest, MemoryAndFileSourcesShareTheParser) {
  const std::string bytes = testing::read_bytes(file("imu_bz2.bag"));
  const MemorySource mem({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                         "mem.bag");
  const BagRead a = read_ros1_bag(mem, {"/mag"});
  const BagRead b = read_bag(file("imu_bz2.bag"), {"/mag"});
  ASSERT_EQ(a.table.rows(), b.table.rows());
  for (std::size_t c = 0; c < 3; ++c)
    EXPECT_EQ(a.table.columns[c].values, b.table.columns[c].values);
  EXPECT_EQ(a.table.time.values, b.table.time.values);
}

// CDR by hand: encapsulation 00 01 00 00, then offsets relative to its end.
void put_f64(std::vector<std::uint8_t>& b, std::size_t payload_offset, double v) {
  std::memcpy(b.data() + 4 + payload_offset, &v, 8);
}
void put_u32(std::vector<std::uint8_t>& b, std::size_t payload_offset, std::uint32_t v) {
  std::memcpy(b.data() + 4 + payload_offset, &v, 4);
}

TEST(CdrDecoder, ImuFieldsAtTheirAlignedOffsets) {
  // frame_id "imu": sec @0, nanosec @4, length 4 @8, "imu\0" @12..15, orientation @16 (already
  // 8-aligned), orientation_covariance @48, angular_velocity @120, its covariance @144,
  // linear_acceleration @216, its covariance @240, end @312.
  std::vector<std::uint8_t> b(4 + 312, 0);
  b[1] = 1;  // little endian
  put_u32(b, 0, 12);
  put_u32(b, 4, 345);
  put_u32(b, 8, 4);
  std::memcpy(b.data() + 4 + 12, "imu", 4);
  put_f64(b, 16, 99.0);   // orientation.x: not a column
  put_f64(b, 48, -99.0);  // covariance: not a column
  for (int k = 0; k < 3; ++k) put_f64(b, 120 + 8 * k, 0.5 + k);
  for (int k = 0; k < 3; ++k) put_f64(b, 216 + 8 * k, -9.5 - k);
  double row[6];
  EXPECT_EQ(decode_cdr_message(BagMessageType::imu, b, row, "hand"), 12'000'000'345);
  EXPECT_EQ(row[0], 0.5);
  EXPECT_EQ(row[2], 2.5);
  EXPECT_EQ(row[3], -9.5);
  EXPECT_EQ(row[5], -11.5);
  // One byte short: the last covariance does not fit.
  b.pop_back();
  EXPECT_THAT(message_of<IoError>([&] { decode_cdr_message(BagMessageType::imu, b, row, "hand"); }),
              HasSubstr("linear_acceleration_covariance"));
  // frame_id "imu_link" (9 bytes with the NUL, @12..20): padding to 24 for the orientation.
  std::vector<std::uint8_t> c(4 + 320, 0);
  c[1] = 1;
  put_u32(c, 8, 9);
  std::memcpy(c.data() + 4 + 12, "imu_link", 9);
  put_f64(c, 24 + 104, 7.25);           // angular_velocity.x
  put_f64(c, 24 + 104 + 96 + 16, 3.0);  // linear_acceleration.z
  EXPECT_EQ(decode_cdr_message(BagMessageType::imu, c, row, "hand"), 0);
  EXPECT_EQ(row[0], 7.25);
  EXPECT_EQ(row[5], 3.0);
  // A string without its NUL, and an encapsulation that is not CDR.
  c[4 + 20] = 'x';
  EXPECT_THAT(message_of<IoError>([&] { decode_cdr_message(BagMessageType::imu, c, row, "hand"); }),
              HasSubstr("ending in a NUL byte"));
  c[1] = 2;
  EXPECT_THAT(message_of<IoError>([&] { decode_cdr_message(BagMessageType::imu, c, row, "hand"); }),
              HasSubstr("expected 00 01 (CDR little endian) or 00 00"));
}

TEST(CdrDecoder, BigEndianVector3StampedAndFloat64) {
  // Vector3Stamped, frame_id "" (length 1: the NUL @12), vector @16.
  std::vector<std::uint8_t> b(4 + 40, 0);
  b[7] = 3;   // sec = 3 (big endian @0)
  b[15] = 1;  // length 1
  const double v = -1.0 / 3.0;
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  for (int i = 0; i < 8; ++i) b[4 + 32 + i] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
  double row[3];
  EXPECT_EQ(decode_cdr_message(BagMessageType::vector3_stamped, b, row, "be"), 3'000'000'000);
  EXPECT_EQ(row[2], v);
  std::vector<std::uint8_t> f(12, 0);
  f[1] = 1;
  std::memcpy(f.data() + 4, &v, 8);
  EXPECT_EQ(decode_cdr_message(BagMessageType::float64, f, row, "f"), 0);
  EXPECT_EQ(row[0], v);
}

TEST(Ros1Decoder, ImuFieldsArePacked) {
  // seq @0, secs @4, nsecs @8, frame_id length @12, "imu" @16..18, orientation @19 (no padding),
  // angular_velocity @19+104, linear_acceleration @19+104+96.
  std::vector<std::uint8_t> b(19 + 296, 0);
  const std::uint32_t head[4] = {1, 20, 30, 3};
  std::memcpy(b.data(), head, 16);
  std::memcpy(b.data() + 16, "imu", 3);
  const double g = 0.125, a = 9.80665;
  std::memcpy(b.data() + 19 + 104 + 8, &g, 8);
  std::memcpy(b.data() + 19 + 104 + 96 + 16, &a, 8);
  double row[6];
  EXPECT_EQ(decode_ros1_message(BagMessageType::imu, b, row, "ros1"), 20'000'000'030);
  EXPECT_EQ(row[1], g);
  EXPECT_EQ(row[5], a);
  b.resize(100);
  EXPECT_THAT(
      message_of<IoError>([&] { decode_ros1_message(BagMessageType::imu, b, row, "ros1"); }),
      HasSubstr("orientation"));
}

TEST_F(BagTest, CorruptBagsGiveClearErrors) {
  struct Case {
    const char* file;
    const char* topic;
    std::vector<const char*> parts;
  };
  const std::vector<Case> io_errors = {
      {"wrong_op.bag",
       "",
       {"wrong_op.bag", "record at offset 4117", "op code 0x09", "expected 0x05"}},
      {"chunk_past_end.bag", "", {"chunk_pos", "past the end", "file size"}},
      {"index_past_end.bag", "", {"record at offset 13", "index_pos", "past the end of the file"}},
      {"bad_size.bag", "", {"record at offset 4117", "declares an uncompressed size", "holds"}},
      {"bad_size_lz4.bag", "", {"declares an uncompressed size", "lz4"}},
      {"truncated_chunk.bag",
       "",
       {"record at offset 4117", "runs past the end of the file", "truncated"}},
      {"md5.bag",
       "",
       {"/imu", "md5sum 0123456789abcdef0123456789abcdef",
        "expected 6a62c6daae103f4ff57a132d6f95cec2"}},
      {"v12.bag", "", {"before 2.0", "#ROSBAG V2.0"}},
      {"x.mcap", "", {"MCAP", "ros2 bag convert -i in_bag -o out.yaml", "storage_id: sqlite3"}},
      {"mcapdir", "", {"storage_identifier 'mcap'", "ros2 bag convert"}},
      {"zstddir", "", {"compression_format 'zstd'", "ros2 bag convert"}},
      {"nomessages.db3", "", {"nomessages.db3", "no 'messages' table"}},
      {"short_blob.db3", "", {"short_blob.db3", "orientation", "row id 2"}},
      {"empty_topic.db3", "/quiet", {"'/quiet'", "has no messages"}},
  };
  for (const auto& c : io_errors) {
    SCOPED_TRACE(c.file);
    const std::string m =
        message_of<IoError>([&] { read_bag(file(c.file), BagReadOptions{c.topic}); });
    for (const char* part : c.parts) EXPECT_THAT(m, HasSubstr(part));
  }
  const std::vector<Case> arg_errors = {
      {"imu_none.bag", "/nope", {"no topic '/nope'", "/imu (sensor_msgs/Imu, 600 messages)"}},
      {"imu_none.bag",
       "/note",
       {"std_msgs/String", "which latent does not read", "sensor_msgs/MagneticField"}},
      {"two_imu.bag", "", {"2 sensor_msgs/Imu topics", "give --topic", "/imu2"}},
      {"two_imu.db3",
       "",
       {"2 sensor_msgs/Imu topics", "/imu_be (sensor_msgs/msg/Imu, 20 messages)"}},
      {"imu.db3", "/empty", {"sensor_msgs/msg/Temperature", "which latent does not read"}},
  };
  for (const auto& c : arg_errors) {
    SCOPED_TRACE(c.file);
    const std::string m =
        message_of<InvalidArgument>([&] { read_bag(file(c.file), BagReadOptions{c.topic}); });
    for (const char* part : c.parts) EXPECT_THAT(m, HasSubstr(part));
  }
}

TEST(Ros1Parser, TruncationsOfAValidHeaderAreErrors) {
  // Every prefix of a minimal bag header fails with an IoError, never reads out of bounds.
  std::string b = "#ROSBAG V2.0\n";
  std::string h;
  auto field = [&](const std::string& f) {
    const std::uint32_t n = static_cast<std::uint32_t>(f.size());
    h.append(reinterpret_cast<const char*>(&n), 4);
    h += f;
  };
  field(std::string("op=\x03", 4));
  field(std::string("index_pos=") + std::string(8, '\0'));
  field(std::string("conn_count=") + std::string(4, '\0'));
  field(std::string("chunk_count=") + std::string(4, '\0'));
  const std::uint32_t hl = static_cast<std::uint32_t>(h.size()), dl = 0;
  b.append(reinterpret_cast<const char*>(&hl), 4);
  b += h;
  b.append(reinterpret_cast<const char*>(&dl), 4);
  const MemorySource full({reinterpret_cast<const std::uint8_t*>(b.data()), b.size()}, "min.bag");
  EXPECT_TRUE(list_ros1_topics(full).empty());  // a valid, empty bag
  EXPECT_THAT(message_of<InvalidArgument>([&] { read_ros1_bag(full); }),
              HasSubstr("no sensor_msgs/Imu topic"));
  for (std::size_t n = 0; n < b.size(); ++n) {
    const MemorySource cut({reinterpret_cast<const std::uint8_t*>(b.data()), n}, "cut.bag");
    EXPECT_THAT(message_of<IoError>([&] { list_ros1_topics(cut); }), HasSubstr("cut.bag")) << n;
  }
}

}  // namespace
}  // namespace latent::io
