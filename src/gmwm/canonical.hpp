#pragma once
// Canonical component order (internal): makes the fit independent of the order in the model text
// ("WN+GM+RW" ≡ "RW+WN+GM", MATHS 4.3) and fixes the labels of several AR1/GM (ordered by φ).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "latent/process/model.hpp"

namespace latent::gmwm::detail {

// Rank of a process code: WN, QN, RW, DR first, then the others by code.
int code_rank(const process::Process& p);
// φ-equivalent of a correlated component (AR1 φ, GM e^{−β/f}) used to order them; 0 otherwise.
double phi_key(const process::Process& p);

// Returns `m` with its components in canonical order (code rank, then φ-key, stable).
// perm[c] = index in `m` of canonical component c.
process::Model canonical_order(const process::Model& m, std::vector<std::size_t>* perm);

// Maps canonical values back to the user's model (perm from canonical_order on the user's model):
// the k-th component of a given code in the user's text receives the k-th of that code in
// canonical order, i.e. the labels are fixed by φ whatever the text order.
// map[i] = index in the canonical parameter vector of the user's parameter i.
std::vector<Eigen::Index> user_parameter_map(const process::Model& canonical,
                                             const process::Model& user);
// Component map: cmap[k] = canonical component of the user's component k.
std::vector<std::size_t> user_component_map(const process::Model& canonical,
                                            const process::Model& user);

// Parameter offsets of each component (size()+1 entries).
std::vector<Eigen::Index> offsets(const process::Model& m);

}  // namespace latent::gmwm::detail
