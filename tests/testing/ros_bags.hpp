#pragma once
// The test bags of tests/io/write_test_bags.py: ROS 1 bags written by Debian's rosbag (the real
// writer) and ROS 2 .db3 written with sqlite3 and an independent CDR serialiser, with the expected
// values as CSV (integer ns stamp, then %.17g values), and corrupt variants.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace latent::testing {

// Runs the script with Debian's /usr/bin/python3 (where python3-rosbag is installed, not a pyenv
// python on PATH). Returns "" on success, else the reason, for a test failure (never a skip).
inline std::string write_test_bags(const std::filesystem::path& dir, int seed, int n) {
  const std::filesystem::path log = dir / "write_test_bags.log";
  const std::string cmd = std::string("/usr/bin/python3 '") + LATENT_SOURCE_DIR +
                          "/tests/io/write_test_bags.py' '" + dir.string() + "' " +
                          std::to_string(seed) + " " + std::to_string(n) + " >'" + log.string() +
                          "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  std::error_code ec;
  std::filesystem::remove(log, ec);
  if (rc != 0)
    return "writing the test bags failed (" + cmd + "): " + ss.str() +
           "\nthe ROS 1 writer (python3-rosbag, python3-roslz4, python3-sensor-msgs, "
           "python3-geometry-msgs, python3-std-msgs for /usr/bin/python3) is needed: run "
           "scripts/setup.sh";
  return "";
}

}  // namespace latent::testing
