// End-to-end tests of `latent select` on files written by `latent simulate`.
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "testing/temp_dir.hpp"

namespace latent::testing {
namespace {

class SelectCli : public ::testing::Test {
 protected:
  TempDir dir;
  std::string q(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  std::string read(const std::string& name) const {
    std::ifstream f(dir / name);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  void SetUp() override {
    // Two columns at 100 Hz: the course's WN + AR1 + RW (as GM: β = −ln 0.9 · 100 /s) and a WN +
    // RW.
    const auto r = run_cli(
        "simulate --model 'WN(1)+GM(beta=10.536,sigma2_gm=0.5263)+RW(1e-4)' "
        "--model 'WN(1e-2)+RW(1e-6)' --n 100000 --rate 100 --seed 4 --names a,b --units rad/s "
        "-o " +
            q("s.csv"),
        dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
};

TEST_F(SelectCli, RanksEveryCandidateAndWritesTheSelectedModel) {
  const auto r = run_cli("select " + q("s.csv") + " --rate 100 --model 'WN+RW+2*GM' -o " +
                             q("sel.json") + " --model-out " + q("best.txt"),
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The table: one ranking per column with its selected model, then the selected fit.
  EXPECT_NE(r.out.find("column 'a': 11 candidates"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("column 'b': 11 candidates"), std::string::npos);
  EXPECT_NE(r.out.find("selected: "), std::string::npos);
  EXPECT_NE(r.out.find("GMWM fit of 'a'"), std::string::npos);
  const auto j = nlohmann::json::parse(read("sel.json"));
  ASSERT_EQ(j["columns"].size(), 2u);
  for (const auto& col : j["columns"]) {
    ASSERT_EQ(col["candidates"].size(), 11u);  // 2·2·3 − 1
    std::set<std::string> models;
    int selected = 0;
    double last = -1;
    for (const auto& c : col["candidates"]) {
      models.insert(c["model"].get<std::string>());
      selected += c["selected"].get<bool>();
      const double crit = c["criterion"].get<double>();
      EXPECT_GE(crit, last);  // ranked by WVIC
      last = crit;
      EXPECT_GE(c["optimism"].get<double>(), 0.0);
      if (c["selected"].get<bool>()) {
        EXPECT_EQ(c["model"], col["selected"]);
        EXPECT_TRUE(c["equivalent"].get<bool>());
        EXPECT_FALSE(c["degenerate"].get<bool>());
      }
    }
    EXPECT_EQ(models.size(), 11u);
    EXPECT_EQ(selected, 1);
    EXPECT_EQ(col["fit"]["status"], "ok") << col["fit"]["message"];
  }
  // Column b is WN + RW: selected without a spurious GM... at least with both of its components.
  const std::string b = j["columns"][1]["selected"];
  EXPECT_NE(b.find("WN"), std::string::npos);
  EXPECT_NE(b.find("RW"), std::string::npos);
  // The model file is accepted by fit --model @FILE (one line per column).
  const auto f = run_cli("fit " + q("s.csv") + " --rate 100 --model @" + q("best.txt") +
                             " --start @" + q("best.txt") + " --json",
                         dir.path());
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto jf = nlohmann::json::parse(f.out);
  EXPECT_EQ(jf["columns"].size(), 2u);
}

TEST_F(SelectCli, CsvHasOneRowPerCandidateAndColumn) {
  const auto r = run_cli("select " + q("s.csv") +
                             " --rate 100 --columns b --model 'WN+RW+DR' --criterion "
                             "smallest-adequate --csv",
                         dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "column,rank,model,parameters,objective,optimism,criterion,j_statistic,j_dof,"
            "j_p_value,status,degenerate,equivalent,selected");
  int rows = 0, selected = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(line.rfind("b,", 0), 0u) << line;
    selected += line.back() == '1';
  }
  EXPECT_EQ(rows, 7);
  EXPECT_EQ(selected, 1);
}

TEST_F(SelectCli, OrderOfTheMaximalModelGivesTheSameRanking) {
  const auto a = run_cli(
      "select " + q("s.csv") + " --rate 100 --columns a --model 'WN+RW+2*GM' --csv", dir.path());
  const auto b = run_cli(
      "select " + q("s.csv") + " --rate 100 --columns a --model 'GM+RW+GM+WN' --csv", dir.path());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // Same numbers, rank by rank; the model texts follow each maximal model's order.
  auto fields = [](const std::string& csv) {
    std::vector<std::string> out;
    std::istringstream in(csv);
    std::string line;
    while (std::getline(in, line)) {
      // Drop the model text (3rd field).
      const auto c2 = line.find(',', line.find(',') + 1), c3 = line.find(',', c2 + 1);
      out.push_back(line.substr(0, c2) + line.substr(c3));
    }
    return out;
  };
  EXPECT_EQ(fields(a.out), fields(b.out));
}

}  // namespace
}  // namespace latent::testing
