// End-to-end tests of `latent imu` (and the progress line of the long verbs) on files written by
// `latent simulate`.
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "latent/process/model.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

namespace fs = std::filesystem;

class ImuCli : public ::testing::Test {
 protected:
  TempDir dir;
  std::string q(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  void SetUp() override {
    // Gyros in deg/s (WN 1e-4 (deg/s)², RW 1e-10), accelerometers in g (WN 1e-8 g², RW 1e-14),
    // 2^17 samples at 100 Hz: the tool must convert both to SI.
    const std::string g = "--model 'WN(1e-4)+RW(1e-10)' ", a = "--model 'WN(1e-8)+RW(1e-14)' ";
    const auto r = run_cli("simulate " + g + g + g + a + a + a +
                               "--n 131072 --rate 100 --seed 5 "
                               "--names gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z "
                               "--units deg/s,deg/s,deg/s,g,g,g -o " +
                               q("imu.csv"),
                           dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
};

double fitted(const nlohmann::json& fit, const std::string& component, const std::string& name) {
  for (const auto& e : fit["engineering"])
    if (e["component"] == component && e["name"] == name) return e["value"].get<double>();
  return std::nan("");
}

TEST_F(ImuCli, CalibratesSixAxesIntoADirectoryWithKalibrAndModelFiles) {
  const auto r =
      run_cli("imu " + q("imu.csv") + " --rate 100 --model WN+RW+GM -o " + q("calib"), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("angle_random_walk"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("calibrated 6 axes"), std::string::npos) << r.err;
  const fs::path calib = dir / "calib";
  for (const char* f : {"summary.json", "summary.csv", "imu.yaml", "gyro_models.txt",
                        "accel_models.txt", "model_gyro_x.txt", "model_accel_z.txt"})
    EXPECT_TRUE(fs::is_regular_file(calib / f)) << f;
  const auto j = nlohmann::json::parse(read_file(calib / "summary.json"));
  ASSERT_EQ(j["axes"].size(), 6u);
  double gyro_nd = 0, gyro_rw = 0, accel_nd = 0, accel_rw = 0;
  for (const auto& ax : j["axes"]) {
    const bool gyro = ax["sensor"] == "gyro";
    EXPECT_EQ(ax["unit"], gyro ? "rad/s" : "m/s²");
    const auto& fit = ax["selection"]["fit"];
    EXPECT_EQ(fit["unit"], gyro ? "rad/s" : "m/s²");
    const double nd = fitted(fit, "WN", "noise_density");
    ASSERT_TRUE(std::isfinite(nd)) << ax["column"];
    // The truth in SI: √(σ²/f) times the unit factor (deg → rad, g → m/s²).
    const double truth = gyro ? 1e-3 * std::numbers::pi / 180 : 1e-5 * 9.80665;
    // n = 2^17 gives ν̂₁ a relative SE of about √(2/n) = 0.4 %, N half of it; 3 % is 15 SE and
    // still catches a wrong unit factor (deg → rad is 57×, g → m/s² 9.8×).
    EXPECT_NEAR(nd, truth, 0.03 * truth) << ax["column"];
    double rw2 = 0;
    for (const auto& e : fit["engineering"]) {
      if (e["component"] == "RW" && e["name"] == "rate_random_walk")
        rw2 += std::pow(e["value"].get<double>(), 2);
      if (e["name"] == "driving_psd") rw2 += e["value"].get<double>();
    }
    (gyro ? gyro_nd : accel_nd) = std::max(gyro ? gyro_nd : accel_nd, nd);
    (gyro ? gyro_rw : accel_rw) = std::max(gyro ? gyro_rw : accel_rw, std::sqrt(rw2));
    // The datasheet row is the fit's value in datasheet units (ARW deg/√h, VRW m/s/√h).
    for (const auto& row : j["datasheet"]) {
      if (row["column"] != ax["column"] || row["symbol"] != "N") continue;
      const double k = gyro ? 180 / std::numbers::pi * 60 : 60;
      EXPECT_NEAR(row["gmwm"]["value"].get<double>(), nd * k, 1e-12 * nd * k);
      EXPECT_EQ(row["unit"], gyro ? "deg/√h" : "m/s/√h");
      // The IEEE 952 read-off touches the curve where WN dominates: within the scatter of σ̂
      // (the minimum over noisy scales is biased low by a few SEs at most).
      EXPECT_GE(row["allan"].get<double>(), 0.95 * nd * k);
      EXPECT_LE(row["allan"].get<double>(), 1.10 * nd * k);
    }
  }
  // Kalibr: the largest value over each sensor's axes, GMs folded into the random walk; the YAML
  // round-trips through a YAML parser to the same doubles.
  const YAML::Node y = YAML::LoadFile((calib / "imu.yaml").string());
  EXPECT_DOUBLE_EQ(y["gyroscope_noise_density"].as<double>(), gyro_nd);
  EXPECT_DOUBLE_EQ(y["gyroscope_random_walk"].as<double>(), gyro_rw);
  EXPECT_DOUBLE_EQ(y["accelerometer_noise_density"].as<double>(), accel_nd);
  EXPECT_DOUBLE_EQ(y["accelerometer_random_walk"].as<double>(), accel_rw);
  EXPECT_DOUBLE_EQ(y["update_rate"].as<double>(), 100.0);
  EXPECT_NE(read_file(calib / "imu.yaml").find("folded"), std::string::npos);
  // The model files feed the other verbs: one axis to simulate, the three gyros to nav's format.
  const auto s = run_cli("simulate --model @" + q("calib/model_gyro_x.txt") +
                             " --n 1000 --rate 100 -o " + q("again.csv"),
                         dir.path());
  EXPECT_EQ(s.exit_code, 0) << s.err;
  // kf takes a one-model file as its process model (the model has no DR: WN+RW+GM maximal).
  const auto k = run_cli("kf --model " + q("calib/model_gyro_x.txt") + " " + q("again.csv") +
                             " --rate 100 -o " + q("states.csv"),
                         dir.path());
  EXPECT_EQ(k.exit_code, 0) << k.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "states.csv"));
  // The per-sensor files are what nav reads (three axes each): a 5 s straight line at 1 m/s.
  {
    std::ofstream t(dir / "traj.csv");
    t << "t_s,x_N_m,x_E_m,x_D_m,roll_rad,pitch_rad,yaw_rad\n";
    for (int i = 0; i <= 500; ++i) t << i / 100.0 << "," << i / 100.0 << ",0,0,0,0,0\n";
  }
  const auto nav = run_cli("nav mc --trajectory " + q("traj.csv") + " --runs 2 --gyro-model @" +
                               q("calib/gyro_models.txt") + " --accel-model @" +
                               q("calib/accel_models.txt") + " -o " + q("mc.json"),
                           dir.path());
  EXPECT_EQ(nav.exit_code, 0) << nav.err;
  // The calibration directory as a whole: truth and one of the compared filters, beside a
  // white-noise-only filter, on the same realisations. The JSON names each filter with the
  // directory's models, read at the directory's rate (summary.json).
  fs::create_directory(dir / "wn");
  std::ofstream(dir / "wn" / "gyro_models.txt") << "WN(sigma2=1e-6)\n";
  std::ofstream(dir / "wn" / "accel_models.txt") << "WN(sigma2=1e-4)\n";
  const auto cmp =
      run_cli("nav mc --trajectory " + q("traj.csv") + " --runs 2 --truth-model " + q("calib") +
                  " --compare gmwm=" + q("calib") + "," + q("wn") + " -o " + q("cmp.json"),
              dir.path());
  ASSERT_EQ(cmp.exit_code, 0) << cmp.err;
  EXPECT_NE(cmp.out.find("2 filter models on the same 2 runs"), std::string::npos) << cmp.out;
  const auto cj = nlohmann::json::parse(read_file(dir / "cmp.json"));
  ASSERT_EQ(cj["filters"].size(), 2u);
  EXPECT_EQ(cj["filters"][0]["name"], "gmwm");
  EXPECT_EQ(cj["filters"][1]["name"], "wn");
  EXPECT_EQ(cj["filters"][1]["states"], 9);
  EXPECT_EQ(cj["truth_gyro_models"], cj["filters"][0]["gyro_models"]);
  {
    // The filter's models are the file's lines (after "gyro_x: "), as parsed at 100 Hz.
    const std::string lines = read_file(calib / "gyro_models.txt");
    const auto x = lines.find("gyro_x: ");
    ASSERT_NE(x, std::string::npos) << lines;
    const std::string text = lines.substr(x + 8, lines.find('\n', x) - x - 8);
    auto m = process::Model::parse(text);
    m.set_rate_hz(100);
    EXPECT_EQ(cj["filters"][0]["gyro_models"][0], m.to_string());
  }
  // nav run takes the directory too (pure inertial over the emulated, noise-free IMU).
  ASSERT_EQ(run_cli("nav emulate --trajectory " + q("traj.csv") + " -o " + q("imu.csv"), dir.path())
                .exit_code,
            0);
  const auto nr = run_cli("nav run --trajectory " + q("traj.csv") + " --imu " + q("imu.csv") +
                              " --filter-model " + q("calib") + " -o " + q("est.csv"),
                          dir.path());
  EXPECT_EQ(nr.exit_code, 0) << nr.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "est.csv"));
  // nav tune from the directory's read-offs (WN+GM per sensor) on the 5 s run with GNSS at 1 Hz
  // writes a model directory that nav mc compares with the GMWM's.
  {
    std::ofstream g(dir / "gnss.csv");
    g << "t_s,x_N_m,x_E_m,x_D_m\n";
    for (int s = 1; s <= 5; ++s) g << s << "," << s << ",0,0\n";
  }
  const auto tn =
      run_cli("nav tune --trajectory " + q("traj.csv") + " --imu " + q("imu.csv") + " --gnss " +
                  q("gnss.csv") + " --start " + q("calib") + " -o " + q("tuned") + " --json",
              dir.path());
  ASSERT_EQ(tn.exit_code, 0) << tn.err;
  const auto tj = nlohmann::json::parse(tn.out);
  EXPECT_EQ(tj["command"], "nav tune");
  EXPECT_EQ(tj["gnss_used"], 5);
  EXPECT_GE(tj["loglik"].get<double>(), tj["loglik_start"].get<double>());
  EXPECT_EQ(tj["start"]["gyro"].get<std::string>().rfind("WN(", 0), 0u) << tj["start"];
  EXPECT_NE(tj["start"]["gyro"].get<std::string>().find("+GM("), std::string::npos);
  const std::string tuned = read_file(dir / "tuned" / "gyro_models.txt");
  EXPECT_NE(tuned.find("gyro_z: " + tj["tuned"]["gyro"].get<std::string>()), std::string::npos)
      << tuned;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "tuned" / "summary.json")), tj);
  const auto tc = run_cli("nav mc --trajectory " + q("traj.csv") + " --runs 2 --truth-model " +
                              q("calib") + " --compare gmwm=" + q("calib") + ",kf=" + q("tuned"),
                          dir.path());
  EXPECT_EQ(tc.exit_code, 0) << tc.err;
  const std::string gm = read_file(calib / "gyro_models.txt");
  EXPECT_EQ(std::count(gm.begin(), gm.end(), '\n'), 4) << gm;  // header + x, y, z
  // summary.csv: one row per datasheet row.
  const std::string csv = read_file(calib / "summary.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            j["datasheet"].size() + 1);
}

TEST_F(ImuCli, GyroOnlyRecordingsGetNoKalibrFileAndSayWhy) {
  const auto r0 = run_cli(
      "simulate --model 'WN(1e-4)+RW(1e-10)' --model 'WN(1e-4)+RW(1e-10)' "
      "--n 65536 --rate 100 --seed 2 --names wx,wy -o " +
          q("g.csv"),
      dir.path());
  ASSERT_EQ(r0.exit_code, 0) << r0.err;
  const auto r =
      run_cli("imu " + q("g.csv") + " --rate 100 --gyro-unit rad/s --model WN+RW -o " + q("out"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no imu.yaml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out" / "imu.yaml"));
  EXPECT_TRUE(fs::exists(dir / "out" / "model_wy.txt"));
  const auto j = nlohmann::json::parse(read_file(dir / "out" / "summary.json"));
  EXPECT_TRUE(j["kalibr"].is_null());
  EXPECT_EQ(j["axes"].size(), 2u);
}

// Runs `latent <args>` with stderr on a pseudo-terminal (stdout to a file) and returns what the
// terminal received.
std::string stderr_on_a_terminal(const std::string& args, const fs::path& scratch) {
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    const int out =
        ::open((scratch / "tty_stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(out, STDOUT_FILENO);
    const std::string cmd = std::string("'") + LATENT_CLI_PATH + "' " + args;
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string got;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child has closed the terminal
    got.append(buf, static_cast<std::size_t>(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  return got;
}

TEST_F(ImuCli, ProgressLineOnlyOnATerminalAndNotWithQuiet) {
  const std::string args =
      "imu " + q("imu.csv") + " --rate 100 --columns gyro_x,gyro_y --model 'WN+RW+DR+2*GM'";
  const std::string tty = stderr_on_a_terminal(args, dir.path());
  // Redrawn in place: carriage return, erase line, stage, done/total, elapsed, ETA.
  EXPECT_NE(tty.find("\r\x1b[2Klatent: imu 1/2 gyro_x: select"), std::string::npos) << tty;
  EXPECT_NE(tty.find("/23 · elapsed "), std::string::npos) << tty;
  EXPECT_NE(tty.find("· ETA "), std::string::npos) << tty;
  EXPECT_NE(tty.find("imu 2/2 gyro_y"), std::string::npos) << tty;
  // Erased before the summary line, which is printed whole.
  EXPECT_NE(tty.find("\r\x1b[2Klatent: calibrated 2 axes"), std::string::npos) << tty;
  const std::string quiet = stderr_on_a_terminal(args + " -q", dir.path());
  EXPECT_EQ(quiet.find("ETA"), std::string::npos) << quiet;
  EXPECT_NE(quiet.find("calibrated 2 axes"), std::string::npos) << quiet;
  // Not a terminal: no progress line either.
  const auto piped = run_cli(args, dir.path());
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find("ETA"), std::string::npos) << piped.err;
  // select shows the same line per column.
  const std::string sel = stderr_on_a_terminal(
      "select " + q("imu.csv") + " --rate 100 --columns gyro_x --model 'WN+RW+DR+2*GM'",
      dir.path());
  EXPECT_NE(sel.find("latent: select gyro_x: candidates"), std::string::npos) << sel;
  // And fit for its bootstrap intervals.
  const std::string fit =
      stderr_on_a_terminal("fit " + q("imu.csv") +
                               " --rate 100 --columns gyro_x --model WN+RW --ci bootstrap "
                               "--bootstrap-replicates 50",
                           dir.path());
  EXPECT_NE(fit.find("latent: fit gyro_x: bootstrap 50/50"), std::string::npos) << fit;
  // And for the near-stationarity test of pooled recordings (and their resampled intervals).
  const std::string pool = stderr_on_a_terminal(
      "fit " + q("imu.csv") + " " + q("imu.csv") +
          " --pool --rate 100 --columns gyro_x "
          "--model WN+RW --stationarity-test --stationarity-replicates 20 --ci bootstrap "
          "--bootstrap-replicates 30",
      dir.path());
  EXPECT_NE(pool.find("latent: fit gyro_x: stationarity 20/20"), std::string::npos) << pool;
  EXPECT_NE(pool.find("latent: fit gyro_x: bootstrap 30/30"), std::string::npos) << pool;
}

}  // namespace
}  // namespace latent::testing
