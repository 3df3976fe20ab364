#pragma once
// Ranking and choice shared by select() and select_pooled() (internal).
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

// Sorts by criterion (non-finite last; ties by structure_key) and sets the ranks; returns the
// permutation (ranked[r] was c[order[r]]).
std::vector<std::size_t> rank_candidates(std::vector<Candidate>& c);

// The selected index of ranked candidates: the first eligible (by criterion), or the fewest
// parameters among eligible candidates passing the J-test at opt.fit.alpha (smallest_adequate).
// `message` says when neither rule could be applied.
std::size_t choose_candidate(const std::vector<Candidate>& ranked, const SelectOptions& opt,
                             std::string& message);

}  // namespace latent::gmwm::detail
