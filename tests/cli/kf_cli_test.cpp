// End-to-end tests of `latent kf` with YAML model files.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "latent/process/model.hpp"
#include "latent/statespace/kalman_filter.hpp"
#include "latent/statespace/process_state_space.hpp"
#include "latent/statespace/rts_smoother.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

// Rows of a numeric CSV with one header line.
std::vector<std::vector<double>> read_rows(const std::filesystem::path& p) {
  std::istringstream in(read_file(p));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// |a − b| ≤ 1e-12 · max(1, |b|): the CLI writes 17 significant digits, so the same numbers come
// back to the last bit; 1e-12 leaves room only for a different but equivalent evaluation order.
::testing::AssertionResult close(double a, double b) {
  if (std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b;
}

TEST(KfCli, LocalLevelFromModelTextAndFromMatricesAgreeWithTheLibraryFilter) {
  TempDir dir;
  const auto q = [&](const std::string& n) { return "'" + (dir / n).string() + "'"; };
  const std::string model_text = "RW(gamma2=0.5)+WN(sigma2=2)";
  auto r = run_cli("simulate --model '" + model_text + "' --n 500 --seed 4 -o " + q("y.csv"),
                   dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  write_text(dir / "text.yaml", "model: \"" + model_text + "\"\nrate: 1\n");
  // The same local-level model as matrices: x_{k+1} = x_k + w (Q = 0.5), z = x + v (R = 2), with
  // the random walk's diffuse prior, as the model text gives it (process_state_space).
  write_text(dir / "mat.yaml",
             "Phi: [[1]]\nQ: [[0.5]]\nH: [[1]]\nR: [[2]]\nx0: [0]\nP0: [[0]]\ndiffuse: [true]\n");
  r = run_cli("kf --model " + q("text.yaml") + " " + q("y.csv") + " --rate 1 -o " + q("a.csv"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("kf --model " + q("mat.yaml") + " " + q("y.csv") + " --rate 1 -o " + q("b.csv"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // The library's filter on the same observations (as written by `simulate`, 17 digits).
  const auto y_rows = read_rows(dir / "y.csv");
  ASSERT_EQ(y_rows.size(), 500u);
  Eigen::MatrixXd Z(500, 1);
  for (int k = 0; k < 500; ++k) Z(k, 0) = y_rows[static_cast<std::size_t>(k)].back();
  const auto ss = statespace::process_state_space(process::Model::parse(model_text));
  const auto lib = statespace::kalman_filter(ss.model, Z);
  ASSERT_EQ(lib.status, Status::ok) << lib.message;
  ASSERT_EQ(lib.x_filt.size(), 500u);

  const auto a = read_rows(dir / "a.csv"), b = read_rows(dir / "b.csv");
  ASSERT_EQ(a.size(), 500u);  // columns t, x_0, P_00
  ASSERT_EQ(b.size(), 500u);
  int compared = 0;
  for (std::size_t k = 0; k < 500; ++k) {
    ASSERT_EQ(a[k].size(), 3u);
    ASSERT_EQ(b[k].size(), 3u);
    EXPECT_EQ(a[k][0], static_cast<double>(k));
    for (int c = 1; c < 3; ++c)
      EXPECT_TRUE(close(a[k][c], b[k][c])) << "step " << k << " col " << c;
    EXPECT_TRUE(close(a[k][1], lib.x_filt[k](0))) << "step " << k;
    EXPECT_TRUE(close(a[k][2], lib.P_filt[k](0, 0))) << "step " << k;
    ++compared;
  }
  EXPECT_EQ(compared, 500);
  // Independently of the library: P settles at the local-level steady state. With p = P⁻,
  // p = pR/(p + R) + Q, i.e. p² − Qp − QR = 0, p = (Q + √(Q² + 4QR))/2, and P⁺ = pR/(p + R)
  // (geometric convergence, factor R/(p + R) ≈ 0.61 per step: exact to 1e-12 long before k = 499).
  const double Q = 0.5, R = 2.0, p_ss = (Q + std::sqrt(Q * Q + 4 * Q * R)) / 2;
  EXPECT_TRUE(close(a.back()[2], p_ss * R / (p_ss + R)));

  // Smoothed, as JSON: the RTS smoother of the library's filter, and the log-likelihood.
  r = run_cli("kf --model " + q("mat.yaml") + " " + q("y.csv") + " --rate 1 --smooth --json",
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(nlohmann::json::accept(r.out)) << r.out.substr(0, 200);
  const auto j = nlohmann::json::parse(r.out);
  const auto sm = statespace::rts_smoother(lib);
  ASSERT_EQ(sm.status, Status::ok) << sm.message;
  EXPECT_EQ(j["estimate"], "smoothed");
  EXPECT_TRUE(close(j["loglik"].get<double>(), lib.loglik));
  EXPECT_EQ(j["loglik_steps"].get<int>(), lib.loglik_steps);
  ASSERT_EQ(j["steps"].size(), 500u);
  for (std::size_t k = 0; k < 500; ++k) {
    const auto& sk = j["steps"][k];
    EXPECT_TRUE(close(sk["x"][0].get<double>(), sm.x[k](0))) << "step " << k;
    EXPECT_TRUE(close(sk["P"][0][0].get<double>(), sm.P[k](0, 0))) << "step " << k;
  }
}

TEST(KfCli, BadModelFileIsAClearError) {
  TempDir dir;
  const auto q = [&](const std::string& n) { return "'" + (dir / n).string() + "'"; };
  write_text(dir / "y.csv", "y\n1\n2\n3\n4\n");
  write_text(dir / "bad.yaml", "Phi: [[1, 0], [0, 1]]\nQ: [[1]]\nH: [[1]]\nR: [[1]]\n");
  auto r =
      run_cli("kf --model " + q("bad.yaml") + " " + q("y.csv") + " --rate 1 -o " + q("out.csv"),
              dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.csv"));
}

}  // namespace
}  // namespace latent::testing
