// End-to-end tests of `latent kf` with YAML model files.
#include <algorithm>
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

TEST(KfCli, LocalLevelFromModelTextAndFromMatrices) {
  TempDir dir;
  const auto q = [&](const std::string& n) { return "'" + (dir / n).string() + "'"; };
  auto r =
      run_cli("simulate --model 'RW(gamma2=0.5)+WN(sigma2=2)' --n 500 --seed 4 -o " + q("y.csv"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  write_text(dir / "text.yaml", "model: \"RW(gamma2=0.5)+WN(sigma2=2)\"\nrate: 1\n");
  // The same local-level model as matrices: x_{k+1} = x_k + w (Q = 0.5), z = x + v (R = 2),
  // with a large but proper prior.
  write_text(dir / "mat.yaml",
             "Phi: [[1]]\nQ: [[0.5]]\nH: [[1]]\nR: [[2]]\nx0: [0]\nP0: [[1.0e7]]\n");
  r = run_cli("kf --model " + q("text.yaml") + " " + q("y.csv") + " --rate 1 -o " + q("a.csv"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("kf --model " + q("mat.yaml") + " " + q("y.csv") + " --rate 1 -o " + q("b.csv"),
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string a = read_file(dir / "a.csv"), b = read_file(dir / "b.csv");
  // 500 data rows + header in both.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 501);
  EXPECT_EQ(std::count(b.begin(), b.end(), '\n'), 501);
  r = run_cli("kf --model " + q("mat.yaml") + " " + q("y.csv") + " --rate 1 --smooth --json",
              dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::accept(r.out)) << r.out.substr(0, 200);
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
