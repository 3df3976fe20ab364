// The four message types read from bags, in ROS 1 serialisation and in CDR (ROS 2); the layouts are
// in docs/data.md "ROS bags".
#include <bit>
#include <cstring>
#include <string>

#include "latent/core/error.hpp"
#include "latent/io/bag.hpp"

namespace latent::io {
namespace {

// Reads fields in order. ROS 1 packs them; CDR aligns each to its size, relative to the end of the
// 4-byte encapsulation header, and may be big endian.
class FieldReader {
 public:
  FieldReader(std::span<const std::uint8_t> body, bool align, bool big_endian,
              std::string_view what, std::size_t base)
      : body_(body), align_(align), swap_(big_endian), what_(what), base_(base) {}

  std::uint32_t u32(const char* field) { return load<std::uint32_t>(field); }
  std::int32_t i32(const char* field) { return static_cast<std::int32_t>(u32(field)); }
  double f64(const char* field) { return std::bit_cast<double>(load<std::uint64_t>(field)); }
  void skip_f64(std::size_t n, const char* field) {
    align_to(8);
    need(8 * n, field);
    pos_ += 8 * n;
  }
  // A string: u32 length, then the bytes (CDR: the length counts a terminating NUL).
  void skip_string(const char* field, bool cdr) {
    const std::uint32_t len = u32(field);
    need(len, field);
    if (cdr && (len == 0 || body_[pos_ + len - 1] != 0))
      fail(field, "a CDR string of length " + std::to_string(len) + " ending in a NUL byte");
    pos_ += len;
  }
  std::size_t pos() const { return pos_; }

 private:
  template <class T>
  T load(const char* field) {
    align_to(sizeof(T));
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, body_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (swap_) {
      if constexpr (sizeof(T) == 4)
        v = __builtin_bswap32(v);
      else
        v = __builtin_bswap64(v);
    }
    return v;
  }
  void align_to(std::size_t n) {
    if (align_) pos_ = (pos_ + n - 1) / n * n;
  }
  void need(std::size_t n, const char* field) const {
    if (pos_ > body_.size() || body_.size() - pos_ < n)
      fail(field, std::to_string(n) + " more byte(s) at offset " + std::to_string(base_ + pos_) +
                      " of a " + std::to_string(body_.size() + base_) + "-byte message");
  }
  [[noreturn]] void fail(const char* field, const std::string& expected) const {
    throw IoError(std::string(what_) + ": message too short or malformed at field '" + field +
                  "'; expected " + expected);
  }

  std::span<const std::uint8_t> body_;
  std::size_t pos_ = 0;
  bool align_;
  bool swap_;
  std::string_view what_;
  std::size_t base_;
};

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t stamp_ns(std::int64_t sec, std::uint32_t nsec, std::string_view what) {
  if (nsec >= kNsPerS)
    throw IoError(std::string(what) + ": header stamp nanoseconds " + std::to_string(nsec) +
                  "; expected < 1000000000");
  return sec * kNsPerS + nsec;
}

// Header, then the type's fields (shared by both serialisations, which differ in alignment and
// in the header: ROS 1 has a seq and an unsigned sec).
std::int64_t decode(BagMessageType type, FieldReader& r, std::span<double> out, bool cdr,
                    std::string_view what) {
  if (out.size() < bag_columns(type).size())
    throw InvalidArgument("decode: output row has " + std::to_string(out.size()) +
                          " values; expected " + std::to_string(bag_columns(type).size()));
  if (type == BagMessageType::float64) {
    out[0] = r.f64("data");
    return 0;
  }
  if (type == BagMessageType::other)
    throw InvalidArgument(std::string(what) + ": not a readable type; expected one of " +
                          readable_bag_types());
  std::int64_t stamp = 0;
  if (cdr) {
    const std::int32_t sec = r.i32("header.stamp.sec");
    stamp = stamp_ns(sec, r.u32("header.stamp.nanosec"), what);
  } else {
    (void)r.u32("header.seq");
    const std::uint32_t sec = r.u32("header.stamp.secs");
    stamp = stamp_ns(sec, r.u32("header.stamp.nsecs"), what);
  }
  r.skip_string("header.frame_id", cdr);
  switch (type) {
    case BagMessageType::imu:
      r.skip_f64(4 + 9, "orientation");
      for (int k = 0; k < 3; ++k) out[k] = r.f64("angular_velocity");
      r.skip_f64(9, "angular_velocity_covariance");
      for (int k = 0; k < 3; ++k) out[3 + k] = r.f64("linear_acceleration");
      r.skip_f64(9, "linear_acceleration_covariance");
      break;
    case BagMessageType::magnetic_field:
      for (int k = 0; k < 3; ++k) out[k] = r.f64("magnetic_field");
      r.skip_f64(9, "magnetic_field_covariance");
      break;
    default:  // vector3_stamped
      for (int k = 0; k < 3; ++k) out[k] = r.f64("vector");
      break;
  }
  return stamp;
}

}  // namespace

BagMessageType bag_message_type(std::string_view type) {
  auto is = [&](std::string_view pkg, std::string_view name) {
    const std::string ros1 = std::string(pkg) + "/" + std::string(name);
    const std::string ros2 = std::string(pkg) + "/msg/" + std::string(name);
    return type == ros1 || type == ros2;
  };
  if (is("sensor_msgs", "Imu")) return BagMessageType::imu;
  if (is("sensor_msgs", "MagneticField")) return BagMessageType::magnetic_field;
  if (is("geometry_msgs", "Vector3Stamped")) return BagMessageType::vector3_stamped;
  if (is("std_msgs", "Float64")) return BagMessageType::float64;
  return BagMessageType::other;
}

std::vector<ColumnHeader> bag_columns(BagMessageType type) {
  switch (type) {
    case BagMessageType::imu:
      return {{"gyro_x", "rad/s"},  {"gyro_y", "rad/s"},  {"gyro_z", "rad/s"},
              {"accel_x", "m/s^2"}, {"accel_y", "m/s^2"}, {"accel_z", "m/s^2"}};
    case BagMessageType::magnetic_field:
      return {{"mag_x", "T"}, {"mag_y", "T"}, {"mag_z", "T"}};
    case BagMessageType::vector3_stamped:
      return {{"x", ""}, {"y", ""}, {"z", ""}};
    case BagMessageType::float64:
      return {{"data", ""}};
    default:
      return {};
  }
}

std::string readable_bag_types() {
  return "sensor_msgs/Imu, sensor_msgs/MagneticField, geometry_msgs/Vector3Stamped, "
         "std_msgs/Float64 (ROS 2: sensor_msgs/msg/Imu, ...)";
}

std::int64_t decode_ros1_message(BagMessageType type, std::span<const std::uint8_t> data,
                                 std::span<double> out, std::string_view what) {
  FieldReader r(data, /*align=*/false, /*big_endian=*/false, what, 0);
  return decode(type, r, out, /*cdr=*/false, what);
}

std::int64_t decode_cdr_message(BagMessageType type, std::span<const std::uint8_t> data,
                                std::span<double> out, std::string_view what) {
  if (data.size() < 4)
    throw IoError(std::string(what) + ": " + std::to_string(data.size()) +
                  "-byte CDR message; expected at least the 4-byte encapsulation header");
  if (data[0] != 0 || data[1] > 1)
    throw IoError(std::string(what) + ": CDR encapsulation " + std::to_string(data[0]) + " " +
                  std::to_string(data[1]) +
                  "; expected 00 01 (CDR little endian) or 00 00 (CDR big endian)");
  FieldReader r(data.subspan(4), /*align=*/true, /*big_endian=*/data[1] == 0, what, 4);
  return decode(type, r, out, /*cdr=*/true, what);
}

}  // namespace latent::io
