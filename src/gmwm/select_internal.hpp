#pragma once
// Ranking and choice shared by select() and select_pooled() (internal).
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "latent/gmwm/select.hpp"

namespace latent::gmwm::detail {

// "GM[2] is a random walk over the fitted levels (...)" for the first GM/AR1 of m that
// random_walk_equivalent() (degeneracy.hpp) calls a RW over `taus` (standard errors se of ν̂
// there), "" if none.
std::string random_walk_like(const process::Model& m, std::span<const double> taus,
                             const Eigen::VectorXd& se);

// A candidate whose fastest GM/AR1 stands in for a white noise, or whose slowest one for a random
// walk, that the maximal model has and the candidate lacks: `smaller` is the index (into the
// candidates as given) of the candidate with the WN/RW in its place (one parameter fewer), and
// `message` says so. A stand-in is reported when the smaller candidate passes its J-test at
// `alpha` (it is adequate for the data without the GM's extra bend) or `equivalent(smaller, i)`
// holds (the data cannot tell the two apart; docs/gmwm.md). Only eligible candidates are checked.
// The smaller one must be eligible, or at a bound with components whose WV is negligible at every
// one of `taus` (the fitted scales), in which case `smaller` is the eligible candidate without them
// (its fit is that one's).
struct StandIn {
  std::size_t candidate = 0, smaller = 0;
  std::string message;
};
std::vector<StandIn> stand_ins(const std::vector<Candidate>& c, const process::Model& maximal,
                               double alpha, std::span<const double> taus,
                               const std::function<bool(std::size_t, std::size_t)>& equivalent);

// Sorts by criterion (non-finite last; ties by structure_key) and sets the ranks; returns the
// permutation (ranked[r] was c[order[r]]).
std::vector<std::size_t> rank_candidates(std::vector<Candidate>& c);

// The selected index of ranked candidates: the first eligible (by criterion) — where the first is
// a stand-in, the candidate it stands in for (Candidate::stands_in_for, followed to its end) — or
// the fewest parameters among eligible candidates passing the J-test at opt.fit.alpha
// (smallest_adequate; stand-ins are not eligible).
// `message` says when neither rule could be applied.
std::size_t choose_candidate(const std::vector<Candidate>& ranked, const SelectOptions& opt,
                             std::string& message);

}  // namespace latent::gmwm::detail
