// End-to-end tests of `latent fit` on files written by `latent simulate`.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

class FitCli : public ::testing::Test {
 protected:
  TempDir dir;
  std::string q(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  bool exists(const std::string& name) const { return std::filesystem::exists(dir / name); }
  void simulate(const std::string& args) {
    auto r = run_cli("simulate " + args, dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static double param(const nlohmann::json& col, const std::string& name, const char* key) {
    for (const auto& p : col["parameters"])
      if (p["name"] == name) return p[key].get<double>();
    ADD_FAILURE() << "no parameter " << name;
    return NAN;
  }
};

TEST_F(FitCli, RecoversWhiteNoisePlusRandomWalkAndRoundTripsTheModel) {
  // Truth WN(σ² = 1e-4) + RW(γ² = 1e-9) at 100 Hz, N = 2^18 (fixed seed). The 95 % intervals must
  // cover the truth (each fails with probability ≈ 5 % for a random seed; the seed is fixed).
  simulate(
      "--model 'WN(sigma2=1e-4)+RW(gamma2=1e-9)' --n 262144 --rate 100 --seed 11 "
      "--names gyro_x --units rad/s -o " +
      q("imu.csv"));
  auto r = run_cli(
      "fit " + q("imu.csv") + " --rate 100 --model 'WN+RW' --json --model-out " + q("fitted.txt"),
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& col = j["columns"][0];
  EXPECT_EQ(col["status"], "ok") << col["message"];
  for (const auto& [name, truth] : {std::pair{"WN.sigma2", 1e-4}, std::pair{"RW.gamma2", 1e-9}}) {
    EXPECT_LT(param(col, name, "ci_low"), truth) << name;
    EXPECT_GT(param(col, name, "ci_high"), truth) << name;
  }
  // Engineering units: WN noise density = σ/√f (MATHS §1.4) = 1e-2/10 = 1e-3 rad/s/√Hz.
  bool found = false;
  for (const auto& e : col["engineering"]) {
    if (e["component"] == "WN" && e["name"] == "noise_density") {
      found = true;
      EXPECT_NEAR(e["value"].get<double>(), 1e-3, 0.05e-3);
      EXPECT_EQ(e["unit"], "rad/s/√Hz");
    }
  }
  EXPECT_TRUE(found);
  // Everything a later step needs is in the JSON.
  for (const char* key : {"model", "theta", "covariance", "wv", "omega_kind", "settings", "seed",
                          "j_test", "objective"})
    EXPECT_TRUE(col.contains(key)) << key;
  EXPECT_EQ(col["wv"]["fitted_components"][0].size(), 2u);

  // The fitted model text feeds `simulate --model @FILE`.
  ASSERT_TRUE(exists("fitted.txt"));
  r = run_cli("simulate --model @" + q("fitted.txt") + " --n 1000 --rate 100 -o " + q("re.npy"),
              dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(exists("re.npy"));
}

TEST_F(FitCli, ComponentOrderDoesNotChangeTheFit) {
  simulate(
      "--model 'WN(sigma2=1)+AR1(phi=0.99,sigma2=0.01)+RW(gamma2=1e-6)' --n 65536 --seed 5 -o " +
      q("x.csv"));
  auto a = run_cli("fit " + q("x.csv") + " --rate 1 --model 'WN+AR1+RW' --json", dir.path());
  auto b = run_cli("fit " + q("x.csv") + " --rate 1 --model 'RW+WN+AR1' --json", dir.path());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out)["columns"][0];
  const auto jb = nlohmann::json::parse(b.out)["columns"][0];
  for (const char* name : {"WN.sigma2", "AR1.phi", "AR1.sigma2", "RW.gamma2"})
    EXPECT_DOUBLE_EQ(param(ja, name, "value"), param(jb, name, "value")) << name;
  EXPECT_DOUBLE_EQ(ja["objective"].get<double>(), jb["objective"].get<double>());
}

// `key: value` lines of a flat YAML file.
std::map<std::string, std::string> yaml_scalars(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string v = line.substr(colon + 1);
    v.erase(0, v.find_first_not_of(' '));
    out[line.substr(0, colon)] = v;
  }
  return out;
}

TEST_F(FitCli, KalibrYamlFromSixAxes) {
  // Six axes in non-SI units (deg/s, mg), with different noise levels per axis so that the rule
  // across axes (Kalibr takes one value per sensor: the largest, most conservative) picks the
  // white noise and the random walk from different axes.
  const char* names[6] = {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z"};
  const char* models[6] = {
      "'WN(sigma2=7.6e-5)+RW(gamma2=1e-10)'", "'WN(sigma2=3.0e-4)+RW(gamma2=2e-11)'",
      "'WN(sigma2=1.0e-4)+RW(gamma2=4e-11)'", "'WN(sigma2=6.9e-3)+RW(gamma2=1e-8)'",
      "'WN(sigma2=2.0e-3)+RW(gamma2=5e-8)'",  "'WN(sigma2=1.5e-2)+RW(gamma2=2e-9)'"};
  std::string sim = "--n 65536 --rate 100 --seed 2";
  for (const char* m : models) sim += std::string(" --model ") + m;
  simulate(sim +
           " --names gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z "
           "--units deg/s,deg/s,deg/s,mg,mg,mg -o " +
           q("imu.csv"));
  auto r = run_cli(
      "fit " + q("imu.csv") + " --rate 100 --model 'WN+RW' -q --json --kalibr " + q("imu.yaml"),
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["columns"].size(), 6u);
  // MATHS §1.4 from the fitted per-sample parameters: noise density σ/√f, random-walk density
  // γ·√f, in SI units (deg → rad: π/180; mg → m/s²: 9.80665e-3).
  const double f = 100.0, deg = M_PI / 180.0, mg = 9.80665e-3;
  double nd[2] = {0, 0}, rw[2] = {0, 0};  // max over the axes of [gyro, accel]
  for (int c = 0; c < 6; ++c) {
    const auto& col = j["columns"][static_cast<std::size_t>(c)];
    ASSERT_EQ(col["column"], names[c]);
    const int s = c < 3 ? 0 : 1;
    const double k = s == 0 ? deg : mg;
    nd[s] = std::max(nd[s], std::sqrt(param(col, "WN.sigma2", "value")) / std::sqrt(f) * k);
    rw[s] = std::max(rw[s], std::sqrt(param(col, "RW.gamma2", "value")) * std::sqrt(f) * k);
  }
  const auto y = yaml_scalars(read_file(dir / "imu.yaml"));
  const auto value = [&](const std::string& key) -> double {
    const auto it = y.find(key);
    if (it == y.end()) {
      ADD_FAILURE() << "no key " << key;
      return NAN;
    }
    return std::stod(it->second);
  };
  // The YAML carries the shortest round-trip form and the JSON 17 digits: 1e-12 relative is
  // rounding only.
  EXPECT_NEAR(value("gyroscope_noise_density") / nd[0], 1.0, 1e-12);
  EXPECT_NEAR(value("gyroscope_random_walk") / rw[0], 1.0, 1e-12);
  EXPECT_NEAR(value("accelerometer_noise_density") / nd[1], 1.0, 1e-12);
  EXPECT_NEAR(value("accelerometer_random_walk") / rw[1], 1.0, 1e-12);
  EXPECT_EQ(value("update_rate"), 100.0);
  EXPECT_EQ(y.count("rostopic"), 1u);
  // The fits are near the truth (so the maxima above come from the axes the truth says: gyro_y's
  // white noise and gyro_x's random walk; acc_z's white noise and acc_y's random walk).
  EXPECT_NEAR(nd[0] / (std::sqrt(3.0e-4 / f) * deg), 1.0, 0.02);
  EXPECT_NEAR(nd[1] / (std::sqrt(1.5e-2 / f) * mg), 1.0, 0.02);
}

TEST_F(FitCli, BadInputFailsCleanly) {
  simulate("--model 'WN(1)' --n 4096 -o " + q("wn.csv"));
  {
    std::ofstream f(dir / "const.csv");
    f << "x\n";
    for (int i = 0; i < 1000; ++i) f << "1.5\n";
  }
  {
    std::ofstream f(dir / "short.csv");
    f << "x\n1\n2\n3\n4\n5\n6\n7\n8\n";
  }
  struct Case {
    std::string file, model, expect;
  };
  const Case cases[] = {
      {"wn.csv", "WN+WN", "WN"},               // not identifiable
      {"wn.csv", "WN+FOO", "FOO"},             // unknown process
      {"const.csv", "WN", "constant"},         // all-constant series
      {"short.csv", "WN+RW+2*AR1", "levels"},  // more parameters than levels
      {"wn.csv", "WN(", "column 4"},           // unparsable
  };
  for (const auto& c : cases) {
    auto r = run_cli("fit " + q(c.file) + " --rate 1 --model '" + c.model + "' -o " +
                         q("fit.json") + " --model-out " + q("m.txt"),
                     dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.model << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.model << "\n" << r.err;
    EXPECT_FALSE(exists("fit.json")) << c.model;
    EXPECT_FALSE(exists("m.txt")) << c.model;
  }
}

TEST_F(FitCli, LocalLevelByMaximumLikelihood) {
  // RW+WN is the local-level model; MLE through the Kalman filter must recover it.
  simulate("--model 'RW(gamma2=0.5)+WN(sigma2=2)' --n 3000 --seed 9 -o " + q("ll.csv"));
  auto r =
      run_cli("fit " + q("ll.csv") + " --rate 1 --model 'RW+WN' --method mle --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto col = nlohmann::json::parse(r.out)["columns"][0];
  EXPECT_EQ(col["method"], "mle");
  EXPECT_LT(param(col, "WN.sigma2", "ci_low"), 2.0);
  EXPECT_GT(param(col, "WN.sigma2", "ci_high"), 2.0);
  EXPECT_LT(param(col, "RW.gamma2", "ci_low"), 0.5);
  EXPECT_GT(param(col, "RW.gamma2", "ci_high"), 0.5);
  r = run_cli("fit " + q("ll.csv") + " --rate 1 --model 'RW+WN' --method em --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["columns"][0]["method"], "em");
}

TEST_F(FitCli, MleEngineeringIntervalsStayInTheirDomain) {
  // GM with a correlation time (5000 s) longer than the record (1e4 samples at 1 Hz): φ = e^-2e-4
  // is so close to 1 that a log-scale delta interval of φ crosses 1. The intervals of quantities
  // that depend on one parameter are the image of that parameter's interval: φ < 1, T_c > 0, β > 0.
  simulate("--model 'WN(sigma2=1)+GM(beta=2e-4,sigma2_gm=0.1)' --n 10000 --rate 1 --seed 21 -o " +
           q("gm.csv"));
  auto r =
      run_cli("fit " + q("gm.csv") + " --rate 1 --model 'WN+GM' --method mle --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto col = nlohmann::json::parse(r.out)["columns"][0];
  int checked = 0;
  for (const auto& e : col["engineering"]) {
    if (!e.contains("ci_low")) continue;
    const double lo = e["ci_low"].get<double>(), hi = e["ci_high"].get<double>();
    const double v = e["value"].get<double>();
    EXPECT_LE(lo, v) << e.dump();
    EXPECT_GE(hi, v) << e.dump();
    if (e["name"] == "phi") {
      EXPECT_GT(lo, 0.0) << e.dump();
      EXPECT_LT(hi, 1.0) << e.dump();
      ++checked;
    }
    if (e["name"] == "correlation_time" || e["name"] == "beta") {
      EXPECT_GT(lo, 0.0) << e.dump();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
}  // namespace latent::testing
