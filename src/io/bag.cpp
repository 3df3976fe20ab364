// Byte sources, bag detection by content, topic choice and the table of a topic (bag.hpp).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "io/bag_detail.hpp"
#include "latent/core/error.hpp"

namespace latent::io {

void MemorySource::read(std::uint64_t offset, void* dst, std::size_t n) const {
  if (offset > bytes_.size() || bytes_.size() - offset < n)
    throw IoError(name_ + ": read of " + std::to_string(n) + " byte(s) at offset " +
                  std::to_string(offset) + " past the end (" + std::to_string(bytes_.size()) +
                  " bytes)");
  if (n) std::memcpy(dst, bytes_.data() + offset, n);
}

FileSource::FileSource(const std::filesystem::path& path) : name_(path.string()) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw IoError(name_ + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int e = errno;
    ::close(fd_);
    throw IoError(name_ + ": " + std::strerror(e));
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

FileSource::~FileSource() {
  if (fd_ >= 0) ::close(fd_);
}

void FileSource::read(std::uint64_t offset, void* dst, std::size_t n) const {
  auto* p = static_cast<char*>(dst);
  while (n > 0) {
    const ssize_t got = ::pread(fd_, p, n, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0)
      throw IoError(name_ + ": read at offset " + std::to_string(offset) + ": " +
                    std::strerror(errno));
    if (got == 0)
      throw IoError(name_ + ": unexpected end of file at offset " + std::to_string(offset));
    p += got;
    n -= static_cast<std::size_t>(got);
    offset += static_cast<std::uint64_t>(got);
  }
}

BagKind detect_bag(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return std::filesystem::is_regular_file(path / "metadata.yaml", ec) ? BagKind::ros2_dir
                                                                        : BagKind::none;
  std::ifstream in(path, std::ios::binary);
  char m[16] = {};
  in.read(m, sizeof m);
  const std::string_view head(m, static_cast<std::size_t>(in.gcount()));
  if (head.starts_with("#ROSBAG V2.0\n")) return BagKind::ros1;
  if (head.starts_with("#ROSBAG V")) return BagKind::ros1_old;
  if (head.starts_with(std::string_view("SQLite format 3\0", 16))) return BagKind::ros2_sqlite;
  if (head.starts_with("\x89MCAP0\r\n")) return BagKind::mcap;
  return BagKind::none;
}

namespace detail {

std::string convert_hint() {
  return "convert it to a sqlite3 bag: ros2 bag convert -i in_bag -o out.yaml, where out.yaml "
         "holds `output_bags: [{uri: out_bag, storage_id: sqlite3}]` (docs/data.md)";
}

}  // namespace detail

namespace {

[[noreturn]] void refuse(const std::filesystem::path& path, BagKind kind) {
  if (kind == BagKind::mcap)
    throw IoError(path.string() + ": an MCAP bag, which latent does not read; " +
                  detail::convert_hint());
  if (kind == BagKind::ros1_old)
    throw IoError(path.string() +
                  ": a ROS 1 bag of a format before 2.0; expected '#ROSBAG V2.0' (migrate it with "
                  "`rosbag fix` or record it again)");
  throw IoError(path.string() +
                ": not a bag; expected a ROS 1 bag ('#ROSBAG V2.0'), a ROS 2 .db3 (SQLite) or a "
                "ROS 2 bag directory with a metadata.yaml");
}

}  // namespace

std::vector<BagTopic> list_bag_topics(const std::filesystem::path& path) {
  const BagKind kind = detect_bag(path);
  if (kind == BagKind::ros1) return list_ros1_topics(FileSource(path));
  if (kind == BagKind::ros2_sqlite || kind == BagKind::ros2_dir)
    return detail::list_ros2_topics(path);
  refuse(path, kind);
}

BagRead read_bag(const std::filesystem::path& path, const BagReadOptions& options) {
  const BagKind kind = detect_bag(path);
  if (kind == BagKind::ros1) return read_ros1_bag(FileSource(path), options);
  if (kind == BagKind::ros2_sqlite || kind == BagKind::ros2_dir)
    return detail::read_ros2_bag(path, options);
  refuse(path, kind);
}

namespace detail {

BagColumns::BagColumns(BagMessageType type)
    : type_(type), cols_(bag_columns(type).size()), row_(bag_columns(type).size()) {}

void BagColumns::reserve(std::size_t n) {
  for (auto& c : cols_) c.reserve(n);
  stamps_.reserve(n);
}

void BagColumns::commit(std::int64_t stamp_ns) {
  for (std::size_t k = 0; k < cols_.size(); ++k) cols_[k].push_back(row_[k]);
  stamps_.push_back(stamp_ns);
}

BagRead BagColumns::finish(std::string topic, std::string type, std::vector<BagTopic> topics,
                           std::string source, bool header_stamps) {
  BagRead r;
  r.topic = std::move(topic);
  r.type = std::move(type);
  r.topics = std::move(topics);
  r.stamp_source = header_stamps ? "header" : "receive";
  r.table.source = std::move(source);
  const auto names = bag_columns(type_);
  for (std::size_t k = 0; k < cols_.size(); ++k)
    r.table.columns.push_back({names[k].name, names[k].unit, std::move(cols_[k])});
  r.table.time.name = "t";
  r.table.time.unit = "s";
  if (!stamps_.empty()) {
    r.start_stamp_ns = stamps_.front();
    r.table.time.values.resize(stamps_.size());
    // Integer differences first, one rounding to double: t_i − t_0 is exact to the nanosecond for
    // spans below 2^53 ns (104 days).
    for (std::size_t i = 0; i < stamps_.size(); ++i)
      r.table.time.values[i] = static_cast<double>(stamps_[i] - stamps_.front()) / 1e9;
  }
  return r;
}

std::string topics_text(const std::vector<BagTopic>& topics) {
  if (topics.empty()) return "(none)";
  std::string s;
  for (const auto& t : topics) {
    if (!s.empty()) s += ", ";
    s += t.name + " (" + t.type + ", " + std::to_string(t.count) + " messages)";
  }
  return s;
}

const BagTopic& choose_topic(const std::vector<BagTopic>& topics, const std::string& topic,
                             const std::string& bag) {
  const BagTopic* chosen = nullptr;
  if (topic.empty()) {
    std::size_t n = 0;
    for (const auto& t : topics)
      if (bag_message_type(t.type) == BagMessageType::imu) {
        chosen = &t;
        ++n;
      }
    if (n != 1)
      throw InvalidArgument(
          bag + ": " +
          (n == 0 ? "no sensor_msgs/Imu topic" : std::to_string(n) + " sensor_msgs/Imu topics") +
          "; give --topic NAME, one of: " + topics_text(topics));
  } else {
    for (const auto& t : topics)
      if (t.name == topic) chosen = &t;
    if (!chosen)
      throw InvalidArgument(bag + ": no topic '" + topic +
                            "'; expected one of: " + topics_text(topics));
  }
  if (bag_message_type(chosen->type) == BagMessageType::other)
    throw InvalidArgument(bag + ": topic '" + chosen->name + "' has type " + chosen->type +
                          ", which latent does not read; expected one of " + readable_bag_types());
  if (chosen->count == 0)
    throw IoError(bag + ": topic '" + chosen->name + "' (" + chosen->type +
                  ") has no messages; expected at least 2");
  return *chosen;
}

}  // namespace detail
}  // namespace latent::io
