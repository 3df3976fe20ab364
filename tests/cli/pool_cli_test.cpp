// End-to-end tests of `latent fit` with several recordings: --pool (MGMWM) and one fit per file.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

class PoolCli : public ::testing::Test {
 protected:
  TempDir dir;
  std::string q(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  void SetUp() override {
    // Three recordings of one gyro, of different lengths, and a fourth with 4× the white noise.
    for (int i = 1; i <= 4; ++i) {
      const std::string wn = i == 4 ? "4e-4" : "1e-4";
      const auto r =
          run_cli("simulate --model 'WN(" + wn + ")+RW(1e-9)+GM(beta=0.5,sigma2_gm=1e-6)' --n " +
                      std::to_string(30000 * i) + " --rate 100 --seed " + std::to_string(i) +
                      " --names gyro_x --units rad/s -o " + q("r" + std::to_string(i) + ".csv"),
                  dir.path());
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
};

TEST_F(PoolCli, PoolsRecordingsAndTestsTheirStationarity) {
  const std::string files = q("r1.csv") + " " + q("r2.csv") + " " + q("r3.csv");
  const auto r = run_cli("fit " + files +
                             " --rate 100 --model WN+RW+GM --pool --stationarity-test "
                             "--stationarity-replicates 39 --json",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["pooled"].get<bool>());
  ASSERT_EQ(j["files"].size(), 3u);
  ASSERT_EQ(j["columns"].size(), 1u);
  const auto& c = j["columns"][0];
  EXPECT_EQ(c["status"], "ok") << c["message"];
  ASSERT_EQ(c["pooled"]["replicates"].size(), 3u);
  EXPECT_EQ(c["pooled"]["replicates"][2]["n"], 90000);
  const auto& t = c["pooled"]["stationarity_test"];
  EXPECT_EQ(t["replicates"], 39);
  // Three recordings of one process: this seed does not reject (the level is checked by the
  // Monte Carlo, gmwm_pooled_mc_test).
  EXPECT_FALSE(t["rejected"].get<bool>()) << t["p_value"];
  // Twice as many recordings, one of them another process: rejected at the smallest p of B = 39.
  const auto r4 = run_cli("fit " + files + " " + q("r4.csv") +
                              " --rate 100 --model WN+RW+GM --pool --stationarity-test "
                              "--stationarity-replicates 39 --json",
                          dir.path());
  ASSERT_EQ(r4.exit_code, 0) << r4.err;
  const auto t4 = nlohmann::json::parse(r4.out)["columns"][0]["pooled"]["stationarity_test"];
  EXPECT_TRUE(t4["rejected"].get<bool>());
  EXPECT_DOUBLE_EQ(t4["p_value"].get<double>(), 1.0 / 40);
}

TEST_F(PoolCli, TheTableNamesThePoolAndTheTestDecision) {
  const auto r = run_cli("fit " + q("r1.csv") + " " + q("r4.csv") +
                             " --rate 100 --model WN+RW+GM --pool --stationarity-test "
                             "--stationarity-replicates 19",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("pooled: 2 recordings, 150000 samples in all"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("near-stationarity test:"), std::string::npos);
  EXPECT_NE(r.out.find("rejected, the recordings are not one process"), std::string::npos);
  EXPECT_NE(r.out.find("objective per recording:"), std::string::npos);
}

TEST_F(PoolCli, SeveralFilesWithoutPoolGiveOneFitPerFile) {
  const auto r = run_cli("fit " + q("r1.csv") + " " + q("r2.csv") +
                             " --rate 100 --model WN+RW+GM --json --model-out " + q("m.txt"),
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["columns"].size(), 2u);
  EXPECT_EQ(j["columns"][0]["column"], "r1/gyro_x");
  EXPECT_EQ(j["columns"][1]["column"], "r2/gyro_x");
  // The model file names each fit; a later fit of a file with that column finds its model.
  std::ifstream f(dir / "m.txt");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("r2/gyro_x: WN("), std::string::npos) << ss.str();
  const auto again = run_cli(
      "fit " + q("r1.csv") + " " + q("r2.csv") + " --rate 100 --model @" + q("m.txt") + " --json",
      dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
}

TEST_F(PoolCli, BootstrapIntervalsResampleTheRecordings) {
  const auto r = run_cli("fit " + q("r1.csv") + " " + q("r2.csv") + " " + q("r3.csv") +
                             " --rate 100 --model WN+RW+GM --pool --ci bootstrap "
                             "--bootstrap-replicates 20 --seed 3 --json",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto c = nlohmann::json::parse(r.out)["columns"][0];
  EXPECT_EQ(c["pooled"]["bootstrap_replicates"], 20);
  for (const auto& p : c["parameters"]) {
    EXPECT_LE(p["ci_low"].get<double>(), p["ci_high"].get<double>()) << p["name"];
  }
}

TEST_F(PoolCli, SelectAcrossRecordingsCrossValidates) {
  const auto r =
      run_cli("select " + q("r1.csv") + " " + q("r2.csv") + " " + q("r3.csv") +
                  " --rate 100 --model WN+RW+2*GM --pool --json --model-out " + q("best.txt"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["pooled"].get<bool>());
  const auto& c = j["columns"][0];
  EXPECT_EQ(c["criterion_kind"], "cv-wvic");
  EXPECT_EQ(c["cross_validation"]["splits"], 3);  // C(3, 2)
  EXPECT_EQ(c["candidates"].size(), 11u);
  const std::string sel = c["selected"];
  EXPECT_NE(sel.find("WN"), std::string::npos) << sel;
  EXPECT_NE(sel.find("GM"), std::string::npos) << sel;
  // The selected model, pooled, as `fit --pool` would report it.
  const auto f = run_cli("fit " + q("r1.csv") + " " + q("r2.csv") + " " + q("r3.csv") +
                             " --rate 100 --model @" + q("best.txt") + " --pool --json",
                         dir.path());
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto fj = nlohmann::json::parse(f.out)["columns"][0];
  EXPECT_EQ(fj["model"], c["fit"]["model"]);
  // The selected fit carries the same per-recording block as `fit --pool` (the report overlays the
  // recordings' WVs with the pooled fit from it).
  ASSERT_EQ(c["fit"]["pooled"]["replicates"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(c["fit"]["pooled"]["replicates"][i]["wv"], fj["pooled"]["replicates"][i]["wv"]) << i;
}

}  // namespace
}  // namespace latent::testing
