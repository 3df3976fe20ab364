// Model selection (MATHS 4.6): candidate enumeration, the optimism, equivalence, degenerate
// candidates and order independence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "gmwm/degeneracy.hpp"
#include "gmwm/optimism.hpp"
#include "gmwm/select_internal.hpp"
#include "gmwm_test_util.hpp"
#include "latent/core/error.hpp"
#include "latent/gmwm/fit.hpp"
#include "latent/gmwm/select.hpp"

namespace latent::gmwm {
namespace {

using ::testing::HasSubstr;

std::set<std::string> keys(const std::vector<process::Model>& ms) {
  std::set<std::string> k;
  for (const auto& m : ms) k.insert(structure_key(m));
  return k;
}

TEST(GmwmSelect, SubModelsAreEveryDistinctSubset) {
  // Π(count + 1) − 1: 2⁴·4 − 1 = 63; WN + 2·AR1 + RW: 2·3·2 − 1 = 11; WN + AR1 + RW: 7 (the
  // counts of METHODS §3 for the last two).
  const auto big = sub_models(process::Model::parse("QN+WN+RW+DR+3*GM"));
  EXPECT_EQ(big.size(), 63u);
  EXPECT_EQ(keys(big).size(), 63u);  // never the same candidate twice
  EXPECT_EQ(sub_models(process::Model::parse("WN+2*AR1+RW")).size(), 11u);
  EXPECT_EQ(sub_models(process::Model::parse("WN+AR1+RW")).size(), 7u);
  // Every candidate is a sub-multiset of the maximal model, and all of them are there.
  std::size_t gm3 = 0, single = 0;
  for (const auto& m : big) {
    std::map<std::string, int> n;
    for (std::size_t k = 0; k < m.size(); ++k) ++n[std::string(m[k].code())];
    EXPECT_LE(n["GM"], 3);
    for (const char* c : {"QN", "WN", "RW", "DR"}) EXPECT_LE(n[c], 1);
    gm3 += n["GM"] == 3;
    single += m.size() == 1;
    EXPECT_FALSE(m.has_values());
  }
  EXPECT_EQ(gm3, 16u);    // 2⁴ choices of the other four codes
  EXPECT_EQ(single, 5u);  // QN, WN, RW, DR, GM
  // Components keep the maximal model's order.
  const auto wr = sub_models(process::Model::parse("RW+WN"));
  ASSERT_EQ(wr.size(), 3u);
  EXPECT_EQ(wr.back().to_string(), "RW+WN");
}

TEST(GmwmSelect, SubModelsRefuseWhatCannotBeSelected) {
  try {
    (void)sub_models(process::Model::parse("WN"));
    FAIL() << "a single component was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected at least two"));
  }
  try {
    (void)sub_models(process::Model::parse("WN+64*GM+64*AR1"));  // 2·65·65 − 1 candidates
    FAIL() << "8449 candidates were accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected at most 1024"));
  }
  EXPECT_THROW((void)sub_models(process::Model::parse("WN+WN+RW")), InvalidArgument);
}

// The hat matrix H = ∂ν(θ̂)/∂ν̂ against refits on a perturbed ν̂ (central differences).
TEST(GmwmSelect, HatMatrixMatchesRefitsOnAPerturbedWv) {
  const auto x = testing::simulate("WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)", 100000, 5);
  Options o;
  o.ci = Intervals::none;
  const Fit f = fit(std::span<const double>(x), process::Model::parse("WN+AR1+RW"), o);
  ASSERT_EQ(f.status, Status::ok) << f.message;
  const int L = f.last_level - f.first_level + 1;
  std::vector<double> taus(static_cast<std::size_t>(L));
  for (int i = 0; i < L; ++i) taus[static_cast<std::size_t>(i)] = f.wv.scales(i);
  const Eigen::VectorXd nu_hat = f.wv.variance.head(L);
  const std::vector<Eigen::Index> all = {0, 1, 2, 3};
  const auto hm = detail::hat_matrix(f.model, taus, nu_hat, f.omega, all);
  EXPECT_TRUE(hm.curvature);
  // Columns of H at three levels: refit with ν̂_j ± h and the same Ω, from θ̂.
  for (const int j : {0, 6, L - 2}) {
    const double h = 1e-4 * nu_hat(j);
    Eigen::VectorXd col(L);
    Eigen::VectorXd nu[2];
    for (int s = 0; s < 2; ++s) {
      variance::WaveletVariance wv = f.wv;
      wv.variance(j) += s == 0 ? h : -h;
      Options ou = o;
      ou.weights = Weights::user;
      ou.omega = f.omega;
      ou.use_start = true;
      const Fit g = fit(wv, f.model, ou);
      nu[s] = g.model.wavelet_variance(taus);
    }
    col = (nu[0] - nu[1]) / (2 * h);
    // Tolerance: the refits converge to ~1e-10 relative in ν; 1e-3 absolute on entries of order
    // 0.1–1 leaves room for the finite-difference error of H's curvature term.
    for (int i = 0; i < L; ++i)
      EXPECT_NEAR(hm.H(i, j), col(i), 1e-3) << "H(" << i << "," << j << ")";
  }
}

// A linear model with Ω = V⁻¹: tr(Ω H V) = tr(H) = p, so the optimism is 2p (AIC's penalty).
TEST(GmwmSelect, OptimismOfALinearModelWithOptimalWeightsIsTwiceItsParameters) {
  const Eigen::MatrixXd V = [] {
    Eigen::MatrixXd v = Eigen::MatrixXd::Zero(6, 6);
    for (int i = 0; i < 6; ++i) v(i, i) = std::pow(0.5, i);
    v(0, 1) = v(1, 0) = 0.2;
    return v;
  }();
  const Eigen::MatrixXd omega = V.inverse();
  const std::vector<double> taus = {2, 4, 8, 16, 32, 64};
  process::Model m = process::Model::parse("WN(1)+RW(0.01)");
  const Eigen::VectorXd nu = m.wavelet_variance(taus);
  const auto hm = detail::hat_matrix(m, taus, nu, omega, {0, 1});
  EXPECT_NEAR(detail::asymptotic_optimism(hm.H, omega, V), 4.0, 1e-8);
}

SelectOptions quick() {
  SelectOptions o;
  o.fit.ci = Intervals::none;
  return o;
}

TEST(GmwmSelect, MissesNoTrueComponentOfTheCourseExample) {
  // The course's example (issue 11): WN 1 + AR1(φ 0.9, σ² 0.1) + RW 1e-4, N = 1e5, fixed seed;
  // maximal model WN + 2·AR1 + RW (11 candidates).
  const auto x = testing::simulate("WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)", 100000, 11);
  SeriesView v;
  v.samples = x;
  const Selection s = select(v, process::Model::parse("WN+2*AR1+RW"), quick());
  ASSERT_EQ(s.candidates.size(), 11u);
  // No true component missing (the underfit the Monte Carlo bounds); spare ones are possible.
  const auto& sel = s.candidates[s.selected];
  EXPECT_TRUE(sel.eligible);
  const auto sel_key = structure_key(sel.model);
  EXPECT_THAT(sel_key, HasSubstr("AR1"));
  EXPECT_THAT(sel_key, HasSubstr("WN"));
  EXPECT_EQ(s.fit.status, Status::ok) << s.fit.message;
  for (std::size_t i = 0; i < s.candidates.size(); ++i) {
    const auto& c = s.candidates[i];
    EXPECT_EQ(c.rank, static_cast<int>(i + 1));
    EXPECT_GE(c.optimism, 0.0) << c.text;
    EXPECT_NEAR(c.criterion, c.objective + c.optimism, 1e-12 * std::abs(c.criterion));
    if (i > 0) {
      EXPECT_LE(s.candidates[i - 1].criterion, c.criterion);
    }
    // The truth is equivalent to the selected model; models with nothing for the slow part (no
    // RW, no second AR1) or without the white noise are far worse than sampling noise allows.
    const auto k = structure_key(c.model);
    if (k == "AR1+RW+WN") {
      EXPECT_TRUE(c.equivalent);
    }
    if (k == "AR1+WN" || k == "AR1+AR1" || k == "AR1+RW" || k == "RW+WN") {
      EXPECT_FALSE(c.equivalent) << c.text;
    }
  }
  EXPECT_TRUE(s.candidates[s.selected].equivalent);
  // The Ω is the maximal model's, for every candidate.
  EXPECT_EQ(s.omega.rows(), s.maximal.last_level - s.maximal.first_level + 1);
}

TEST(GmwmSelect, ADegenerateCandidateIsNotSelected) {
  // White noise only: the GM of WN + GM has nothing to fit (absorbed or negligible).
  const auto x = testing::simulate("WN(1)", 50000, 3);
  SeriesView v;
  v.samples = x;
  const Selection s = select(v, process::Model::parse("WN+GM"), quick());
  ASSERT_EQ(s.candidates.size(), 3u);
  EXPECT_EQ(s.candidates[s.selected].text, "WN");
  for (const auto& c : s.candidates)
    if (c.text != "WN") {
      EXPECT_FALSE(c.eligible && c.criterion < s.candidates[s.selected].criterion) << c.text;
    }
}

TEST(GmwmSelect, ASlowGmIsARandomWalkOverTheScalesAGmWithItsKneeInsideIsNot) {
  // select() marks a candidate degenerate when a RW matches one of its GMs within one standard
  // error at every fitted level (random_walk_equivalent, degeneracy.hpp).
  // βτ_max = 1e-3: a RW over the scales; β = 1e-3 puts the knee inside them.
  std::vector<double> taus;
  for (int j = 1; j <= 15; ++j) taus.push_back(std::ldexp(1.0, j));
  const Eigen::VectorXd se = Eigen::VectorXd::Constant(15, 1e-3);
  auto gm = process::Model::parse("GM(beta=3e-8,sigma2_gm=1e4)");
  const auto slow = detail::random_walk_equivalent(gm[0], taus, se);
  EXPECT_TRUE(slow.visible);
  EXPECT_LE(slow.max_deviation, detail::kWhiteNoiseDeviation);
  auto knee = process::Model::parse("GM(beta=1e-3,sigma2_gm=1)");
  EXPECT_GT(detail::random_walk_equivalent(knee[0], taus, se).max_deviation, 10.0);
}

TEST(GmwmSelect, AGmStandingInForTheWhiteNoiseOrTheRandomWalkIsFound) {
  // detail::stand_ins on hand-made candidates (fitted values, 1 Hz): the fastest GM/AR1 is paired
  // with the candidate that has a WN in its place, the slowest with the one that has a RW there,
  // only when the maximal model has that WN/RW and the candidate lacks it, and only when the
  // smaller candidate is equivalent (here: a table of which pairs are).
  auto cand = [](const std::string& text, Status status = Status::ok) {
    Candidate c;
    c.status = status;
    const bool eligible = status == Status::ok;
    c.model = process::Model::parse(text);
    c.model.set_rate_hz(1.0);
    c.text = structure_key(c.model);  // as select() writes it: the structure only
    c.eligible = eligible;
    c.criterion = 1.0;
    return c;
  };
  const auto maximal = process::Model::parse("WN+2*AR1+RW");
  std::vector<Candidate> c = {
      cand("AR1(phi=0.02,sigma2=1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)"),  // 0: fast AR1 for the WN
      cand("WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)"),                   // 1: the truth
      cand("WN(1)+AR1(phi=0.9,sigma2=0.1)+AR1(phi=0.9999,sigma2=1)"),   // 2: slow AR1 for the RW
      cand("WN(1)+AR1(phi=0.9,sigma2=0.1)+AR1(phi=0.95,sigma2=1)"),     // 3: the same, not equiv.
      cand("WN(1)+AR1(phi=0.9,sigma2=0.1)"),                            // 4
      cand("AR1(phi=0.5,sigma2=1)+RW(1e-4)"),                           // 5: its WN twin failed
      cand("WN(1)+RW(1e-4)", Status::not_converged),                    // 6
      cand("WN(1)"),                                                    // 7
  };
  std::vector<double> taus;
  for (int j = 1; j <= 15; ++j) taus.push_back(std::ldexp(1.0, j));
  const std::set<std::pair<std::size_t, std::size_t>> equiv = {{1, 0}, {1, 2}, {7, 5}};
  std::vector<std::pair<std::size_t, std::size_t>> asked;
  auto table = [&](std::size_t a, std::size_t b) {
    asked.emplace_back(a, b);
    return equiv.count({a, b}) > 0;
  };
  const auto found = detail::stand_ins(c, maximal, 0.05, taus, table);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].candidate, 0u);
  EXPECT_EQ(found[0].smaller, 1u);
  EXPECT_THAT(found[0].message, HasSubstr("AR1[1] stands in for a WN"));
  EXPECT_THAT(found[0].message, HasSubstr("(" + c[1].text + ", one parameter fewer)"));
  EXPECT_EQ(found[1].candidate, 2u);
  EXPECT_EQ(found[1].smaller, 1u);
  EXPECT_THAT(found[1].message, HasSubstr("AR1[2] stands in for a RW"));
  // Candidate 3 was compared with the truth (its slowest AR1, φ 0.95, for the RW) and is not
  // equivalent. The twin of 5 (a WN for its AR1) and of 4 (a RW for its AR1) is 6, whose fit
  // failed, so neither was compared; 1 and 6 lack nothing.
  const std::vector<std::pair<std::size_t, std::size_t>> expected = {{1, 0}, {1, 2}, {1, 3}};
  EXPECT_EQ(asked, expected);
  // A smaller candidate that passes its J-test is enough: 3 is a stand-in too, and no pair with
  // candidate 1 needs the equivalence test; at p = 0.04 < α it is not enough.
  c[1].j_test.computed = true;
  c[1].j_test.p_value = 0.5;
  asked.clear();
  const auto adequate = detail::stand_ins(c, maximal, 0.05, taus, table);
  ASSERT_EQ(adequate.size(), 3u);
  EXPECT_EQ(adequate[2].candidate, 3u);
  EXPECT_THAT(adequate[2].message, HasSubstr("passes the J-test (p = 0.5)"));
  EXPECT_TRUE(asked.empty());
  c[1].j_test.p_value = 0.04;
  EXPECT_EQ(detail::stand_ins(c, maximal, 0.05, taus, table).size(), 2u);
  c[1].j_test = JTest{};
  // A smaller candidate at a bound whose fit is a smaller eligible one's counts as that one: with
  // its RW collapsed (1e-30: below 1e-6 of the WV at every scale), 6 is candidate 7 (WN), so 5
  // (AR1 for the WN) and 4 (AR1 for the RW) are compared with 7. At a bound without a collapsed
  // component (its fit is no other candidate's) it does not count.
  c[6] = cand("WN(1)+RW(1e-30)", Status::at_bound);
  asked.clear();
  const auto degenerate_twin = detail::stand_ins(c, maximal, 0.05, taus, table);
  ASSERT_EQ(degenerate_twin.size(), 3u);
  EXPECT_EQ(degenerate_twin[2].candidate, 5u);
  EXPECT_EQ(degenerate_twin[2].smaller, 7u);
  EXPECT_THAT(degenerate_twin[2].message,
              HasSubstr("(" + c[6].text + ", one parameter fewer; at a bound, it is WN)"));
  const std::vector<std::pair<std::size_t, std::size_t>> with_seven = {
      {1, 0}, {1, 2}, {1, 3}, {7, 4}, {7, 5}};
  EXPECT_EQ(asked, with_seven);
  c[6] = cand("WN(1)+RW(1e-4)", Status::at_bound);
  asked.clear();
  EXPECT_EQ(detail::stand_ins(c, maximal, 0.05, taus, table).size(), 2u);
  EXPECT_EQ(asked, expected);
  // A maximal model without a RW: no RW stand-in.
  EXPECT_EQ(detail::stand_ins(c, process::Model::parse("WN+2*AR1"), 0.05, taus,
                              [](std::size_t, std::size_t) { return true; })
                .size(),
            1u);
}

TEST(GmwmSelect, AStandInIsNeverTheSmallerCandidateOfAnother) {
  // S1 (a fast AR1 for the WN) would stand in for S2, which stands in for T (its slow AR1 for the
  // RW); every pair "equivalent". Candidates are taken by size: S2 is a stand-in for T, and S1 is
  // not one for S2 (equivalence is not transitive; the chain could end far from S1).
  auto cand = [](const std::string& text, int parameters) {
    Candidate c;
    c.model = process::Model::parse(text);
    c.model.set_rate_hz(1.0);
    c.text = structure_key(c.model);
    c.parameters = parameters;
    c.eligible = true;
    c.criterion = 1.0;
    return c;
  };
  const std::vector<Candidate> c = {
      cand("AR1(phi=0.02,sigma2=1)+AR1(phi=0.9999,sigma2=1)", 4),  // S1
      cand("WN(1)+AR1(phi=0.9999,sigma2=1)", 3),                   // S2
      cand("WN(1)+RW(1e-4)", 2),                                   // T
  };
  std::vector<double> taus;
  for (int j = 1; j <= 15; ++j) taus.push_back(std::ldexp(1.0, j));
  const auto found = detail::stand_ins(c, process::Model::parse("WN+2*AR1+RW"), 0.05, taus,
                                       [](std::size_t, std::size_t) { return true; });
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].candidate, 1u);
  EXPECT_EQ(found[0].smaller, 2u);
}

TEST(GmwmSelect, WvicSelectsTheCandidateAStandInStandsFor) {
  // Ranked: a stand-in S1 for S2, a stand-in S2 for T, then A and T (eligible). WVIC takes T (the
  // chain's end), not A, which is better than T but not what S1 stands for; smallest-adequate
  // never takes a stand-in and picks the fewest parameters passing the J-test.
  auto cand = [](const char* text, int p, bool eligible, const char* stands_in_for, double pj) {
    Candidate c;
    c.text = text;
    c.parameters = p;
    c.eligible = eligible;
    c.degenerate = !eligible;
    c.stands_in_for = stands_in_for;
    c.j_test.computed = true;
    c.j_test.p_value = pj;
    return c;
  };
  const std::vector<Candidate> ranked = {
      cand("WN+3*GM", 7, false, "WN+RW+2*GM", 0.5), cand("WN+RW+2*GM", 6, false, "WN+2*RW", 0.5),
      cand("QN+WN+GM", 4, true, "", 0.5), cand("WN+2*RW", 3, true, "", 0.01)};
  SelectOptions o;
  std::string msg;
  EXPECT_EQ(detail::choose_candidate(ranked, o, msg), 3u);
  o.criterion = Criterion::smallest_adequate;
  EXPECT_EQ(detail::choose_candidate(ranked, o, msg), 2u);
  EXPECT_TRUE(msg.empty()) << msg;
  // A chain that ends at a candidate that is not eligible is not followed: the first eligible.
  auto broken = ranked;
  broken[3].eligible = false;
  o.criterion = Criterion::wvic;
  EXPECT_EQ(detail::choose_candidate(broken, o, msg), 2u);
}

TEST(GmwmSelect, ACandidateWhoseFinalFitFailsIsNotTheAnswer) {
  // One optimiser iteration: every fit stops unconverged, the final fits too. The choice is made
  // again without the failed candidate, a bounded number of times (3), and the result says so.
  const auto x = testing::simulate("WN(1)+AR1(phi=0.9,sigma2=0.1)", 20000, 5);
  SeriesView v;
  v.samples = x;
  SelectOptions o = quick();
  o.fit.max_iterations = 1;
  const Selection s = select(v, process::Model::parse("WN+AR1+RW"), o);
  EXPECT_EQ(s.status, Status::not_converged);
  EXPECT_THAT(s.message, HasSubstr("but its fit with the options failed (not_converged)"));
  int refused = 0;
  for (const auto& c : s.candidates)
    refused +=
        c.message.find("its fit with the options (not_converged) failed") != std::string::npos;
  EXPECT_GE(refused, 1);
  EXPECT_LE(refused, 2);  // the third attempt is the answer, failed or not
}

TEST(GmwmSelect, SaysWhenTheMaximalModelMissesTheData) {
  // A strong AR1 bump that WN + RW + DR cannot follow: J = 608 on 12 dof.
  const auto x = testing::simulate("WN(0.01)+AR1(phi=0.99,sigma2=1)", 100000, 9);
  SeriesView v;
  v.samples = x;
  const Selection s = select(v, process::Model::parse("WN+RW+DR"), quick());
  EXPECT_THAT(s.message, HasSubstr("the maximal model misses the data"));
  const Selection ok = select(v, process::Model::parse("WN+AR1+RW"), quick());
  EXPECT_THAT(ok.message, ::testing::Not(HasSubstr("misses the data")));
}

TEST(GmwmSelect, OrderOfTheMaximalModelDoesNotMatter) {
  const auto x = testing::simulate("WN(1)+AR1(phi=0.95,sigma2=0.05)+RW(1e-5)", 40000, 21);
  SeriesView v;
  v.samples = x;
  const Selection a = select(v, process::Model::parse("WN+2*AR1+RW"), quick());
  const Selection b = select(v, process::Model::parse("AR1+RW+AR1+WN"), quick());
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const auto& ca = a.candidates[i];
    const auto& cb = b.candidates[i];
    EXPECT_EQ(structure_key(ca.model), structure_key(cb.model));
    EXPECT_NEAR(ca.criterion, cb.criterion, 1e-9 * std::abs(ca.criterion)) << ca.text;
    EXPECT_NEAR(ca.optimism, cb.optimism, 1e-6 * std::max(1.0, ca.optimism)) << ca.text;
    EXPECT_EQ(ca.equivalent, cb.equivalent) << ca.text;
    EXPECT_EQ(ca.status, cb.status) << ca.text;
  }
  EXPECT_EQ(a.selected, b.selected);
}

TEST(GmwmSelect, SmallestAdequateTakesTheFewestParametersThatPassTheJTest) {
  const auto x = testing::simulate("WN(1)+AR1(phi=0.9,sigma2=0.1)+RW(1e-4)", 100000, 11);
  SeriesView v;
  v.samples = x;
  SelectOptions o = quick();
  o.criterion = Criterion::smallest_adequate;
  const Selection s = select(v, process::Model::parse("WN+2*AR1+RW"), o);
  const auto& sel = s.candidates[s.selected];
  ASSERT_TRUE(sel.j_test.computed);
  EXPECT_GT(sel.j_test.p_value, o.fit.alpha);
  for (const auto& c : s.candidates) {
    if (c.eligible && c.j_test.computed && c.j_test.p_value > o.fit.alpha) {
      EXPECT_GE(c.parameters, sel.parameters) << c.text;
    }
  }
}

}  // namespace
}  // namespace latent::gmwm
