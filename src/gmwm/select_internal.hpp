#pragma once
// Ranking and choice shared by select() and select_pooled() (internal).
#include <string>
#include <vector>

#include "latent/gmwm/select.hpp"

namespace latent::gmwm::detail {

// Sorts by criterion (non-finite last; ties by structure_key) and sets the ranks; returns the
// permutation (ranked[r] was c[order[r]]).
std::vector<std::size_t> rank_candidates(std::vector<Candidate>& c);

// The selected index of ranked candidates: the first eligible (by criterion), or the fewest
// parameters among eligible candidates passing the J-test at opt.fit.alpha (smallest_adequate).
// `message` says when neither rule could be applied.
std::size_t choose_candidate(const std::vector<Candidate>& ranked, const SelectOptions& opt,
                             std::string& message);

}  // namespace latent::gmwm::detail
