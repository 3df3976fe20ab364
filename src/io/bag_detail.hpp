#pragma once
// Shared by the ROS 1 and ROS 2 readers (internal).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "latent/io/bag.hpp"

namespace latent::io::detail {

// Decoded rows of one topic, column by column.
class BagColumns {
 public:
  explicit BagColumns(BagMessageType type);
  void reserve(std::size_t n);
  std::span<double> row() { return row_; }  // decode into this, then commit()
  void commit(std::int64_t stamp_ns);
  std::size_t size() const { return stamps_.size(); }
  // The table: the type's columns, and the time column t_i − t_0 [s] from the integer stamps.
  BagRead finish(std::string topic, std::string type, std::vector<BagTopic> topics,
                 std::string source, bool header_stamps);

 private:
  BagMessageType type_;
  std::vector<std::vector<double>> cols_;
  std::vector<std::int64_t> stamps_;
  std::vector<double> row_;
};

// options.topic, or the only sensor_msgs/Imu topic. Throws InvalidArgument listing the topics (with
// types and counts) when it does not exist, there is no Imu topic or several, or its type is not
// one we read; IoError when it has no messages.
const BagTopic& choose_topic(const std::vector<BagTopic>& topics, const std::string& topic,
                             const std::string& bag);
std::string topics_text(const std::vector<BagTopic>& topics);

std::vector<BagTopic> list_ros2_topics(const std::filesystem::path& path);
BagRead read_ros2_bag(const std::filesystem::path& path, const BagReadOptions& options);

// The conversion a user needs for what latent does not read (mcap, zstd).
std::string convert_hint();

}  // namespace latent::io::detail
