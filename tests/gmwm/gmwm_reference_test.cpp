// GMWM against the established R implementation (simts 0.2.4) on its own WV and its own diagonal
// Ω (../shared/data/reference/*/gmwm_classical_auto*.{json,csv}; see that folder's README). With
// the same ν̂ and Ω both minimise the same criterion, so our objective must be ≤ theirs and the
// estimates must agree within their standard errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "latent/gmwm/fit.hpp"
#include "latent/process/model.hpp"
#include "testing/shared_data.hpp"

namespace {

std::vector<std::vector<double>> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

void check_case(const std::filesystem::path& dir, const std::string& model_text,
                const std::vector<std::string>& keys) {
  const auto j = nlohmann::json::parse(std::ifstream(dir / "gmwm_classical_auto.json"));
  const auto wv_rows = read_csv(dir / "gmwm_classical_auto_wv.csv");
  const auto om_rows = read_csv(dir / "gmwm_classical_auto_omega.csv");
  const int J = static_cast<int>(wv_rows.size());
  latent::variance::WaveletVariance wv;
  wv.scales.resize(J);
  wv.variance.resize(J);
  wv.edf = Eigen::VectorXd::Ones(J);
  wv.n = j.at("N").get<std::int64_t>();
  Eigen::MatrixXd omega(J, J);
  for (int i = 0; i < J; ++i) {
    wv.scales(i) = wv_rows[static_cast<std::size_t>(i)][0];
    wv.variance(i) = wv_rows[static_cast<std::size_t>(i)][1];
    for (int k = 0; k < J; ++k)
      omega(i, k) = om_rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
  }
  latent::gmwm::Options opt;
  opt.weights = latent::gmwm::Weights::user;
  opt.omega = omega;
  const auto f = latent::gmwm::fit(wv, latent::process::Model::parse(model_text), opt);
  const double theirs = j.at("obj_fun").get<double>();
  // Same criterion: ours ≤ theirs up to the optimiser's stopping tolerance (1e-9 relative).
  EXPECT_LE(f.objective, theirs * (1 + 1e-9)) << dir;
  const auto& table = j.at("summary_asymptotic").at("table");
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const double est = table.at(keys[i]).at("Estimates").get<double>();
    const double se = table.at(keys[i]).at("SE").get<double>();
    EXPECT_NEAR(f.theta(static_cast<Eigen::Index>(i)), est, se) << keys[i];
  }
  ::testing::Test::RecordProperty("objective_ours", std::to_string(f.objective));
  ::testing::Test::RecordProperty("objective_theirs", std::to_string(theirs));
}

TEST(GmwmReference, Sim1WnAr1OnTheirOmega) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  // Parameter order of WN+AR1: WN σ², AR1 φ, AR1 σ² (simts: WN, AR1, SIGMA2).
  check_case(shared / "reference" / "sim1_wn_ar1", "WN+AR1", {"WN", "AR1", "SIGMA2"});
}

TEST(GmwmReference, Sim3QnWnRwDrOnTheirOmega) {
  LATENT_REQUIRE_SHARED_DATA(shared);
  check_case(shared / "reference" / "sim3_qn_wn_rw_dr", "QN+WN+RW+DR", {"QN", "WN", "RW", "DR"});
}

}  // namespace
