// End-to-end tests of the `latent` binary: real files in, exit codes, outputs, no partial files.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

class Cli : public ::testing::Test {
 protected:
  TempDir dir;
  std::string q(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  bool exists(const std::string& name) const { return std::filesystem::exists(dir / name); }
};

TEST_F(Cli, HelpAndUsage) {
  EXPECT_EQ(run_cli("--help", dir.path()).exit_code, 0);
  auto r = run_cli("", dir.path());
  EXPECT_EQ(r.exit_code, 1);
  r = run_cli("allan", dir.path());  // missing input file
  EXPECT_EQ(r.exit_code, 1);
  r = run_cli("nosuchcommand", dir.path());
  EXPECT_EQ(r.exit_code, 1);
}

TEST_F(Cli, SimulateThenCharacterise) {
  // WN(σ² = 4) at 10 Hz: the Haar WV at level 1 (τ = 2) is σ²/2 = 2 (MATHS §1.1).
  auto r = run_cli(
      "simulate --model 'WN(sigma2=4)' --n 65536 --rate 10 --seed 3 --names gyro_x "
      "--units deg/s -o " +
          q("wn.csv"),
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(exists("wn.csv"));

  r = run_cli("info " + q("wn.csv") + " --rate 10 --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["rows"], 65536);
  EXPECT_EQ(info["columns"][0]["name"], "gyro_x");
  EXPECT_EQ(info["columns"][0]["unit"], "deg/s");
  // sd of 65536 N(0, 4) draws: SE(sd) ≈ 2/sqrt(2·65536) = 0.0055; 6 SE bound.
  EXPECT_NEAR(info["columns"][0]["sd"].get<double>(), 2.0, 6 * 0.0055);

  r = run_cli("wv " + q("wn.csv") + " --rate 10 --column gyro_x --csv", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "scale_samples,scale_s,variance,ci_low,ci_high,edf,n_coefficients,column");
  // First data row: level 1, τ = 2 samples = 0.2 s; its 95 % interval must cover the truth 2.0
  // (fails with probability 5 % for a random seed; this seed is fixed).
  const auto line1 = r.out.substr(r.out.find('\n') + 1);
  double tau = 0, tau_s = 0, v = 0, lo = 0, hi = 0;
  ASSERT_EQ(std::sscanf(line1.c_str(), "%lf,%lf,%lf,%lf,%lf", &tau, &tau_s, &v, &lo, &hi), 5);
  EXPECT_EQ(tau, 2.0);
  EXPECT_DOUBLE_EQ(tau_s, 0.2);
  EXPECT_LT(lo, 2.0);
  EXPECT_GT(hi, 2.0);

  r = run_cli("allan " + q("wn.csv") + " --rate 10 --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto av = nlohmann::json::parse(r.out);
  // AV of WN at m = 1 is σ² = 4 (MATHS §1.2: σ²/n).
  EXPECT_EQ(av["columns"][0]["cluster_samples"][0], 1);
  EXPECT_NEAR(av["columns"][0]["variance"][0].get<double>(), 4.0, 6 * 4.0 * std::sqrt(1.0 / 65536));

  r = run_cli(
      "allan " + q("wn.csv") + " --rate 10 --type modified --taus decade -o " + q("mav.csv"),
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(dir / "mav.csv").find("column,cluster_samples,tau_s"), std::string::npos);
}

TEST_F(Cli, SimulateNpyWithComponentsIsReproducible) {
  const std::string model = "'WN(1e-4)+RW(1e-9)+GM(beta=0.01,sigma2_gm=1e-6)'";
  auto r = run_cli(
      "simulate --model " + model + " --n 5000 --rate 100 --seed 7 --components -o " + q("a.npy"),
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli(
      "simulate --model " + model + " --n 5000 --rate 100 --seed 7 --components -o " + q("b.npy"),
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string a = read_file(dir / "a.npy"), b = read_file(dir / "b.npy");
  EXPECT_EQ(a, b);
  // 4 columns (sum + 3 components) × 5000 float64 + header.
  EXPECT_GT(a.size(), 4u * 5000u * 8u);
  r = run_cli("info " + q("a.npy") + " --rate 100 --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["columns"].size(), 4u);
}

TEST_F(Cli, BadInputGivesExitTwoAndNoOutput) {
  write_text(dir / "empty.csv", "");
  write_text(dir / "one.csv", "x\n1.0\n");
  write_text(dir / "text.csv", "x,y\n1,2\n3,abc\n5,6\n");
  write_text(dir / "nan.csv", "x\n1\n2\nnan\n4\n5\n6\n7\n8\n9\n10\n");
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"wv " + q("empty.csv") + " --rate 1", "empty"},
      {"wv " + q("one.csv") + " --rate 1", "sample"},
      {"wv " + q("text.csv") + " --rate 1", "abc"},
      {"wv " + q("text.csv") + " --rate 1 --column nosuch", "nosuch"},
      {"wv " + q("nan.csv") + " --rate 1", "nan.csv:4: column 'x'"},
      {"allan " + q("nan.csv") + " --rate 1", "nan.csv:4: column 'x'"},
  };
  for (const auto& c : cases) {
    auto r = run_cli(c.args + " -o " + q("out.json"), dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one-line error expected: " << r.err;
    EXPECT_FALSE(exists("out.json")) << c.args;
  }
}

TEST_F(Cli, BadRateAndModelText) {
  write_text(dir / "x.csv", "x\n1\n2\n3\n4\n5\n6\n7\n8\n");
  auto r = run_cli("wv " + q("x.csv") + " --rate -5", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;  // usage: rate must be positive
  r = run_cli("wv " + q("x.csv") + " --rate abc", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  r = run_cli("wv " + q("x.csv"), dir.path());  // no rate, no time column
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("rate"), std::string::npos) << r.err;

  struct Case {
    std::string model, expect;
  };
  const Case cases[] = {{"WN(1e-4)+XYZ(3)", "XYZ"},
                        {"WN(-1)", "-1"},
                        {"WN(1e-4", ")"},
                        {"AR1(phi=1.5,sigma2=1)", "1.5"},
                        {"WN+RW", "value"}};
  for (const auto& c : cases) {
    r = run_cli("simulate --model '" + c.model + "' --n 100 -o " + q("sim.npy"), dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.model << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.model << "\n" << r.err;
    EXPECT_FALSE(exists("sim.npy")) << c.model;
  }
}

TEST_F(Cli, TimeColumnInfersRate) {
  std::string s = "time,gyro[rad/s]\n";
  for (int i = 0; i < 200; ++i) s += std::to_string(i * 0.01) + "," + std::to_string(i % 7) + "\n";
  write_text(dir / "t.csv", s);
  auto r = run_cli("info " + q("t.csv") + " --time-column time --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["rate_hz"].get<double>(), 100.0, 1e-6);
  EXPECT_EQ(j["columns"][0]["name"], "gyro");
  EXPECT_EQ(j["columns"][0]["unit"], "rad/s");
}

// Issue 16: the frequency-stability statistics and data preparation through the command line.
TEST_F(Cli, AllanFrequencyStabilityTypesAndPreparation) {
  // A frequency offset of 1e-6 plus a linear frequency drift 1e-9 /s, sampled at 1 Hz.
  {
    std::ofstream f(dir / "y.csv");
    f << "y\n";
    for (int i = 0; i < 1000; ++i) f << 1e-6 + 1e-9 * i << "\n";
  }
  // MTIE of the integrated frequency keeps the offset: over a window of m + 1 phase points the
  // excursion is the frequency sum over m samples, at most (1e-6 + 1e-9·999)·m…; at m = 1 it is
  // the largest y, 1e-6 + 999e-9.
  auto r =
      run_cli("allan " + q("y.csv") + " --rate 1 --convert-to phase --type mtie --taus 1,10 --json",
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["columns"][0]["deviation"][0].get<double>(), 1e-6 + 999e-9, 1e-15);
  EXPECT_EQ(j["convert_to"], "phase");
  // Removing the linear drift leaves nothing: every deviation ≈ 0, and the drift is reported.
  r = run_cli("allan " + q("y.csv") + " --rate 1 --remove-drift linear --type total --json",
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["columns"][0]["drift_removed"]["b"].get<double>(), 1e-9, 1e-18);
  EXPECT_NEAR(j["columns"][0]["drift_removed"]["a"].get<double>(), 1e-6, 1e-15);
  for (const auto& d : j["columns"][0]["deviation"]) EXPECT_LT(d.get<double>(), 1e-15);
  // Time total = τ/√3 · modified total; averaging by 5 multiplies τ₀ by 5.
  r = run_cli("allan " + q("y.csv") + " --rate 1 --type modified-total --taus 2 --json",
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double mtot = nlohmann::json::parse(r.out)["columns"][0]["deviation"][0].get<double>();
  r = run_cli("allan " + q("y.csv") + " --rate 1 --type time-total --taus 2 --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["columns"][0]["deviation"][0].get<double>(),
              2.0 / std::sqrt(3.0) * mtot, 1e-12 * mtot);
  r = run_cli("allan " + q("y.csv") + " --rate 1 --average 5 --taus 1 --json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["columns"][0]["tau_s"][0].get<double>(), 5.0);
  EXPECT_EQ(j["average"], 5);
}

// The direct read of `latent wv` (io::read_f64_column).

std::string without_file(std::string json_text) {  // the "file" field names the input
  auto j = nlohmann::json::parse(json_text);
  j.erase("file");
  return j.dump();
}

// A raw .f64 file of one column and a one-column .npy are read straight into storage; the result
// must be load_series' (two copies), which the same samples in a gzip file and a two-column raw
// file (column 0) go through; a NaN gives load_series' error, a size that is not a whole number of
// doubles too.
TEST_F(Cli, WvReadsRawAndNpyDirectlyWithTheCopiedReadsResults) {
  auto r =
      run_cli("simulate --model 'WN(sigma2=1)+RW(gamma2=1e-4)' --n 50000 --rate 10 --seed 5 -o " +
                  q("x.npy"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("simulate --model 'WN(sigma2=1)+RW(gamma2=1e-4)' --n 50000 --rate 10 --seed 5 -o " +
                  q("x.csv"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The same doubles as raw f64 (the .npy's data after its header), gzip'd, and as column 0 of two.
  std::ifstream in(dir / "x.npy", std::ios::binary);
  const std::string npy((std::istreambuf_iterator<char>(in)), {});
  const std::size_t header = npy.size() - 50000 * 8;
  const std::string raw = npy.substr(header);
  write_text(dir / "x.f64", raw);
  std::string two;
  for (std::size_t i = 0; i < 50000; ++i) two += raw.substr(8 * i, 8) + std::string(8, '\0');
  write_text(dir / "x2.f64", two);
  ASSERT_EQ(std::system(("gzip -c " + q("x.f64") + " > " + q("x.f64.gz")).c_str()), 0);

  auto wv = [&](const std::string& args) {
    const auto res = run_cli("wv " + args + " --rate 10 --json", dir.path());
    EXPECT_EQ(res.exit_code, 0) << args << ": " << res.err;
    return res.exit_code == 0 ? without_file(res.out) : std::string();
  };
  const std::string copied = wv(q("x.f64.gz") + " --format raw");
  ASSERT_FALSE(copied.empty());
  EXPECT_EQ(wv(q("x.f64")), copied);
  EXPECT_EQ(wv(q("x.npy")), copied);
  EXPECT_EQ(wv(q("x.f64") + " --columns 0"), copied);
  EXPECT_EQ(wv(q("x2.f64") + " --raw-columns 2 --columns 0"), copied);
  // A WV of the samples at all: 50000 of WN(1) at level 1 is σ²/2 = 0.5 within 5 % (SE ≈ 0.9 %).
  const auto j = nlohmann::json::parse(copied);
  EXPECT_NEAR(j["columns"][0]["variance"][0].get<double>(), 0.5, 0.025);

  // A NaN: the copied read's message, exit 2.
  std::string nan_raw = raw;
  const double nan = std::nan("");
  std::memcpy(nan_raw.data() + 8 * 123, &nan, 8);
  write_text(dir / "nan.f64", nan_raw);
  ASSERT_EQ(std::system(("gzip -c " + q("nan.f64") + " > " + q("nan.f64.gz")).c_str()), 0);
  const auto mapped_err = run_cli("wv " + q("nan.f64") + " --rate 10", dir.path());
  const auto copied_err = run_cli("wv " + q("nan.f64.gz") + " --format raw --rate 10", dir.path());
  EXPECT_EQ(mapped_err.exit_code, 2);
  EXPECT_EQ(copied_err.exit_code, 2);
  EXPECT_NE(mapped_err.err.find("column '0'"), std::string::npos) << mapped_err.err;
  EXPECT_NE(mapped_err.err.find("nan"), std::string::npos) << mapped_err.err;
  auto tail = [](const std::string& e, const std::string& file) {  // after the file name
    const auto p = e.find(file);
    return p == std::string::npos ? e : e.substr(p + file.size());
  };
  EXPECT_EQ(tail(mapped_err.err, "nan.f64"), tail(copied_err.err, "nan.f64.gz")) << mapped_err.err;
  // Not a whole number of doubles: the copied read reports it.
  write_text(dir / "odd.f64", raw.substr(0, 8 * 100 + 3));
  const auto odd = run_cli("wv " + q("odd.f64") + " --rate 10", dir.path());
  EXPECT_EQ(odd.exit_code, 2);
  EXPECT_NE(odd.err.find("not a multiple of 8"), std::string::npos) << odd.err;
}
}  // namespace
}  // namespace latent::testing
