#pragma once
// ROS 1 (.bag, format 2.0) and ROS 2 (.db3 SQLite, or the bag directory with its metadata.yaml)
// recordings as tables (docs/data.md "ROS bags"). The readers stream: a ROS 1 bag is read chunk by
// chunk into one reusable buffer, a .db3 by iterating its query; only the decoded columns are kept.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "latent/io/table.hpp"

namespace latent::io {

// Random access to the bytes of a recording: the ROS 1 parser reads through it, so that a file and
// a memory buffer (tests, fuzzing) share one parser.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Copies bytes [offset, offset + n) into `dst`; the caller has checked offset + n ≤ size().
  // Throws IoError when the bytes cannot be read.
  virtual void read(std::uint64_t offset, void* dst, std::size_t n) const = 0;
  virtual const std::string& name() const = 0;  // used in every error message
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(std::span<const std::uint8_t> bytes, std::string name)
      : bytes_(bytes), name_(std::move(name)) {}
  std::uint64_t size() const override { return bytes_.size(); }
  void read(std::uint64_t offset, void* dst, std::size_t n) const override;
  const std::string& name() const override { return name_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::string name_;
};

// pread() on an open file; nothing is mapped or read ahead.
class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::filesystem::path& path);  // IoError when it cannot be opened
  ~FileSource() override;
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, void* dst, std::size_t n) const override;
  const std::string& name() const override { return name_; }

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string name_;
};

// The message types read as columns, with their columns (name, unit).
enum class BagMessageType { imu, magnetic_field, vector3_stamped, float64, other };

struct BagTopic {
  std::string name;  // "/imu0"
  std::string type;  // as the bag writes it: "sensor_msgs/Imu" (ROS 1), "sensor_msgs/msg/Imu"
  std::uint64_t count = 0;  // messages
};

struct BagReadOptions {
  // Topic to read; empty = the only sensor_msgs/Imu topic (InvalidArgument listing the topics when
  // there are none or several).
  std::string topic;
};

struct BagRead {
  Table table;                   // the message's columns; table.time = stamps − first stamp [s]
  std::string topic;             // topic read
  std::string type;              // its type as written in the bag
  std::vector<BagTopic> topics;  // every topic of the bag
  std::int64_t start_stamp_ns = 0;  // absolute first stamp [ns since the epoch]
  // Where the stamps come from: "header" (the message's header.stamp) or "receive" (the bag's
  // record time, for std_msgs/Float64 which has no header).
  std::string stamp_source;
};

enum class BagKind { none, ros1, ros1_old, ros2_sqlite, ros2_dir, mcap };
// By content (docs/data.md): "#ROSBAG V2.0\n", "SQLite format 3\0", "\x89MCAP0\r\n"; a directory
// with a metadata.yaml is a ROS 2 bag directory. none for anything else.
BagKind detect_bag(const std::filesystem::path& path);

// The topics of a bag (ROS 1 from its index when the index is valid, else by a scan).
std::vector<BagTopic> list_bag_topics(const std::filesystem::path& path);
// Reads one topic as columns. Throws IoError (content: names the bag, the offset or row, the value
// and what was expected; mcap and zstd are refused with the conversion command) or InvalidArgument
// (topic: unknown, empty, or of a type that is not read; the message lists the topics).
BagRead read_bag(const std::filesystem::path& path, const BagReadOptions& options = {});

// The ROS 1 parser on any byte source (what read_bag uses for a .bag file).
std::vector<BagTopic> list_ros1_topics(const ByteSource& src);
BagRead read_ros1_bag(const ByteSource& src, const BagReadOptions& options = {});

// Message decoders, exposed for the tests and the fuzzer. Each writes one row (bag_columns(type)
// values, in that order) to `out` and returns the header stamp in ns (0 for float64, which has no
// header). Throws IoError naming `what` when the bytes are too short or malformed.
BagMessageType bag_message_type(std::string_view type);  // ROS 1 or ROS 2 spelling; other if not
// read
// The columns of a type: {name, unit} (REP 103 units: rad/s, m/s^2, T).
std::vector<ColumnHeader> bag_columns(BagMessageType type);
// Readable types, for messages: "sensor_msgs/Imu, sensor_msgs/MagneticField, ...".
std::string readable_bag_types();
std::int64_t decode_ros1_message(BagMessageType type, std::span<const std::uint8_t> data,
                                 std::span<double> out, std::string_view what);
std::int64_t decode_cdr_message(BagMessageType type, std::span<const std::uint8_t> data,
                                std::span<double> out, std::string_view what);

}  // namespace latent::io
