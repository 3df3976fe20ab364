#include "canonical.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <string_view>

namespace latent::gmwm::detail {

int code_rank(const process::Process& p) {
  static constexpr std::string_view first[] = {"WN", "QN", "RW", "DR"};
  for (int i = 0; i < 4; ++i) {
    if (p.code() == first[i]) return i;
  }
  return 4;
}

double phi_key(const process::Process& p) {
  if (!p.has_values()) return 0.0;
  const auto info = p.parameter_info();
  for (std::size_t i = 0; i < info.size(); ++i) {
    if (info[i].name == "phi") return p.values()(static_cast<Eigen::Index>(i));
    if (info[i].name == "beta") {
      return std::exp(-p.values()(static_cast<Eigen::Index>(i)) / p.rate_hz());
    }
  }
  return 0.0;
}

process::Model canonical_order(const process::Model& m, std::vector<std::size_t>* perm) {
  std::vector<std::size_t> idx(m.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&m](std::size_t a, std::size_t b) {
    const int ra = code_rank(m[a]);
    const int rb = code_rank(m[b]);
    if (ra != rb) return ra < rb;
    if (m[a].code() != m[b].code()) return m[a].code() < m[b].code();
    return phi_key(m[a]) < phi_key(m[b]);
  });
  process::Model out;
  for (std::size_t c : idx) out.add(m[c].clone());
  out.set_rate_hz(m.rate_hz());
  if (perm) *perm = idx;
  return out;
}

std::vector<Eigen::Index> offsets(const process::Model& m) {
  std::vector<Eigen::Index> off(m.size() + 1, 0);
  for (std::size_t k = 0; k < m.size(); ++k) {
    off[k + 1] = off[k] + static_cast<Eigen::Index>(m[k].size());
  }
  return off;
}

std::vector<std::size_t> user_component_map(const process::Model& canonical,
                                            const process::Model& user) {
  // Canonical components are sorted by (code, φ); assign them to the user's components of the
  // same code in the user's order.
  std::vector<bool> used(canonical.size(), false);
  std::vector<std::size_t> cmap(user.size(), 0);
  for (std::size_t k = 0; k < user.size(); ++k) {
    for (std::size_t c = 0; c < canonical.size(); ++c) {
      if (!used[c] && canonical[c].code() == user[k].code()) {
        used[c] = true;
        cmap[k] = c;
        break;
      }
    }
  }
  return cmap;
}

std::vector<Eigen::Index> user_parameter_map(const process::Model& canonical,
                                             const process::Model& user) {
  const auto cmap = user_component_map(canonical, user);
  const auto off_c = offsets(canonical);
  const auto off_u = offsets(user);
  std::vector<Eigen::Index> map(static_cast<std::size_t>(off_u.back()));
  for (std::size_t k = 0; k < user.size(); ++k) {
    for (Eigen::Index i = 0; i < off_u[k + 1] - off_u[k]; ++i) {
      map[static_cast<std::size_t>(off_u[k] + i)] = off_c[cmap[k]] + i;
    }
  }
  return map;
}

}  // namespace latent::gmwm::detail
