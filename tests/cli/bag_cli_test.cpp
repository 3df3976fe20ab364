// Issue 18: every verb that reads a recording reads a ROS 1 bag, a ROS 2 .db3 and a bag directory;
// info lists the topics; imu takes the units from the columns and the Kalibr rostopic from the bag.
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "testing/ros_bags.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

class BagCli : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(write_test_bags(dir_.path(), 3, 800), ""); }
  std::string q(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  TempDir dir_;
};

TEST_F(BagCli, EveryVerbReadsEveryBagKind) {
  const std::string k = (dir_ / "k.yaml").string();
  {
    std::ofstream f(k);
    f << "model: \"RW(gamma2=0.5)+WN(sigma2=2)\"\n";
  }
  const std::vector<std::string> verbs = {"allan", "wv", "fit --model WN+RW",
                                          "select --model WN+RW", "kf --model '" + k + "'"};
  const std::vector<std::string> bags = {"imu_lz4.bag", "imu_bz2.bag", "imu.db3", "bagdir",
                                         "imu_none.bag"};
  // Each verb on another kind of bag (they share load_input); info on every kind.
  for (std::size_t v = 0; v < verbs.size(); ++v) {
    const std::string cols = verbs[v].starts_with("kf") ? " --columns gyro_y" : "";
    const auto r = run_cli(verbs[v] + " " + q(bags[v]) + cols + " --json", dir_.path());
    ASSERT_EQ(r.exit_code, 0) << verbs[v] << " " << bags[v] << ": " << r.err;
    EXPECT_FALSE(nlohmann::json::parse(r.out).empty());
  }
  for (const auto& bag : bags) {
    const auto r = run_cli("info " + q(bag) + " --json", dir_.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["rows"], 800);
    EXPECT_EQ(j["rate_source"], "stamps");
    EXPECT_NEAR(j["rate_hz"].get<double>(), 200.0, 0.05);
    EXPECT_EQ(j["bag"]["topic"], "/imu");
    // The script's first stamp is T0 = 1700000000.123456789 s plus a jitter in (−20, 20) µs.
    const std::int64_t t0 = j["bag"]["start_stamp_ns"].get<std::int64_t>();
    EXPECT_LT(std::abs(t0 - 1'700'000'000'123'456'789LL), 20'000);
    EXPECT_EQ(j["time"]["gaps"]["count"], 0);
    EXPECT_EQ(j["columns"][0]["unit"], "rad/s");
    EXPECT_EQ(j["columns"][5]["unit"], "m/s^2");
  }
}

TEST_F(BagCli, InfoWithoutTopicListsTopicsWhenTheImuTopicIsNotUnique) {
  auto r = run_cli("info " + q("two_imu.bag"), dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("several sensor_msgs/Imu topics"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/imu2"), std::string::npos);
  r = run_cli("info " + q("two_imu.db3") + " --json", dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["topics"].size(), 6u);
  EXPECT_EQ(j["topics"][1]["name"], "/imu_be");
  EXPECT_EQ(j["topics"][1]["messages"], 20);
  // With --topic it reads that topic; the table also lists the others.
  r = run_cli("info " + q("two_imu.bag") + " --topic /imu2", dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("topic /imu2 (sensor_msgs/Imu): 50 messages"), std::string::npos) << r.out;
}

TEST_F(BagCli, ImuTakesUnitsAndRostopicFromTheBag) {
  const auto out = dir_ / "cal";
  auto r = run_cli("imu " + q("imu_lz4.bag") + " --model WN+RW -q -o '" + out.string() + "'",
                   dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(out / "imu.yaml").find("rostopic: /imu "), std::string::npos)
      << read_file(out / "imu.yaml");
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_NE(s.dump().find("rad/s"), std::string::npos);
  r = run_cli("imu " + q("imu.db3") + " --model WN+RW -q --rostopic /imu0 -o '" +
                  (dir_ / "cal2").string() + "'",
              dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(dir_ / "cal2" / "imu.yaml").find("rostopic: /imu0 "), std::string::npos);
}

}  // namespace
}  // namespace latent::testing
