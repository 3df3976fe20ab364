// ROS 2 bags with the sqlite3 storage (rosbag2's schema: tables topics and messages, CDR
// messages), as one .db3 file or as the directory `ros2 bag record` writes (metadata.yaml and its
// .db3 files in order). docs/data.md "ROS bags".
#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>

#include "io/bag_detail.hpp"
#include "latent/core/error.hpp"

namespace latent::io::detail {
namespace {

namespace fs = std::filesystem;

struct Db {
  sqlite3* db = nullptr;
  std::string name;
  explicit Db(const fs::path& p) : name(p.string()) {
    if (sqlite3_open_v2(p.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      throw IoError(name + ": cannot open as SQLite: " + msg);
    }
  }
  ~Db() { sqlite3_close(db); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
};

struct Stmt {
  sqlite3_stmt* st = nullptr;
  Stmt(const Db& d, const char* sql) {
    if (sqlite3_prepare_v2(d.db, sql, -1, &st, nullptr) != SQLITE_OK)
      throw IoError(d.name + ": " + sqlite3_errmsg(d.db) +
                    "; expected a rosbag2 sqlite3 bag (tables topics and messages)");
  }
  ~Stmt() { sqlite3_finalize(st); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  bool step(const Db& d) {
    const int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw IoError(d.name + ": " + sqlite3_errmsg(d.db));
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(st, col);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
};

// The .db3 files of a bag, in order, after checking what metadata.yaml says about storage and
// compression (mcap and zstd are refused with the conversion command).
std::vector<fs::path> bag_files(const fs::path& path) {
  const bool dir = fs::is_directory(path);
  const fs::path meta = (dir ? path : path.parent_path()) / "metadata.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(meta, ec)) {
    if (dir) throw IoError(path.string() + ": directory without metadata.yaml");
    return {path};
  }
  YAML::Node info;
  std::vector<fs::path> files;
  try {
    info = YAML::LoadFile(meta.string())["rosbag2_bagfile_information"];
    if (!info || !info.IsMap())
      throw IoError(meta.string() +
                    ": no 'rosbag2_bagfile_information' mapping; expected a "
                    "rosbag2 metadata.yaml");
    const std::string storage =
        info["storage_identifier"] ? info["storage_identifier"].as<std::string>() : "";
    if (storage != "sqlite3")
      throw IoError(meta.string() + ": storage_identifier '" + storage +
                    "'; latent reads sqlite3 bags only: " + convert_hint());
    const std::string comp =
        info["compression_format"] ? info["compression_format"].as<std::string>() : "";
    if (!comp.empty())
      throw IoError(meta.string() + ": compression_format '" + comp +
                    "'; latent reads uncompressed bags only: " + convert_hint());
    if (info["relative_file_paths"])
      for (const auto& f : info["relative_file_paths"])
        files.push_back(meta.parent_path() / f.as<std::string>());
  } catch (const YAML::Exception& e) {
    throw IoError(meta.string() + ": " + e.what() + "; expected a rosbag2 metadata.yaml");
  }
  if (!dir) return {path};  // one file of the bag: that file
  if (files.empty())
    throw IoError(meta.string() + ": relative_file_paths is empty; expected the bag's .db3 files");
  for (const auto& f : files)
    if (!fs::is_regular_file(f, ec))
      throw IoError(meta.string() + ": listed file '" + f.string() + "' does not exist");
  return files;
}

struct DbTopic {
  std::int64_t id;
  BagTopic topic;
  std::string serialization;
};

std::vector<DbTopic> db_topics(const Db& d) {
  {
    Stmt s(d, "SELECT name FROM sqlite_master WHERE type='table'");
    bool topics = false, messages = false;
    while (s.step(d)) {
      const std::string n = s.text(0);
      topics = topics || n == "topics";
      messages = messages || n == "messages";
    }
    if (!topics || !messages)
      throw IoError(d.name + ": no '" + std::string(topics ? "messages" : "topics") +
                    "' table; expected a rosbag2 sqlite3 bag (tables topics and messages)");
  }
  std::vector<DbTopic> out;
  Stmt s(d, "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
  while (s.step(d))
    out.push_back({sqlite3_column_int64(s.st, 0), {s.text(1), s.text(2), 0}, s.text(3)});
  Stmt c(d, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
  while (c.step(d)) {
    const std::int64_t id = sqlite3_column_int64(c.st, 0);
    for (auto& t : out)
      if (t.id == id) t.topic.count += static_cast<std::uint64_t>(sqlite3_column_int64(c.st, 1));
  }
  return out;
}

std::vector<BagTopic> merged_topics(const std::vector<fs::path>& files) {
  std::vector<BagTopic> all;
  for (const auto& f : files) {
    const Db d(f);
    for (const auto& t : db_topics(d)) {
      bool merged = false;
      for (auto& a : all)
        if (a.name == t.topic.name && a.type == t.topic.type) {
          a.count += t.topic.count;
          merged = true;
        }
      if (!merged) all.push_back(t.topic);
    }
  }
  return all;
}

}  // namespace

std::vector<BagTopic> list_ros2_topics(const fs::path& path) {
  return merged_topics(bag_files(path));
}

BagRead read_ros2_bag(const fs::path& path, const BagReadOptions& options) {
  const auto files = bag_files(path);
  std::vector<BagTopic> all = merged_topics(files);
  const BagTopic& t = choose_topic(all, options.topic, path.string());
  const BagMessageType type = bag_message_type(t.type);
  const bool header = type != BagMessageType::float64;
  BagColumns cols(type);
  cols.reserve(t.count);
  for (const auto& f : files) {
    const Db d(f);
    for (const auto& dt : db_topics(d)) {
      if (dt.topic.name != t.name) continue;
      if (dt.serialization != "cdr")
        throw IoError(d.name + ": topic " + t.name + " has serialization_format '" +
                      dt.serialization + "'; expected cdr");
      Stmt s(d,
             "SELECT id, timestamp, data FROM messages WHERE topic_id = ? ORDER BY timestamp, id");
      sqlite3_bind_int64(s.st, 1, dt.id);
      const std::string what = d.name + ": message of topic " + t.name + " (" + t.type + ")";
      while (s.step(d)) {
        const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.st, 2));
        const int n = sqlite3_column_bytes(s.st, 2);
        std::int64_t stamp = 0;
        try {
          stamp = decode_cdr_message(type, {blob, static_cast<std::size_t>(n)}, cols.row(), what);
        } catch (const IoError& e) {
          throw IoError(std::string(e.what()) + " (messages row id " +
                        std::to_string(sqlite3_column_int64(s.st, 0)) + ")");
        }
        cols.commit(header ? stamp : sqlite3_column_int64(s.st, 1));
      }
    }
  }
  return cols.finish(t.name, t.type, std::move(all), path.string(), header);
}

}  // namespace latent::io::detail
