#include "degeneracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace latent::gmwm::detail {
namespace {

constexpr double kRandomConstantRatio = 1e-3;  // βΔt·N below this: T_c > 1e3 × record
constexpr double kWhiteNoiseDelta = 50.0;      // βΔt above this: φ < e^{−50} (header)

}  // namespace

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

GmDegeneracy gm_degeneracy(const process::Process& c, const Eigen::VectorXd& values,
                           double n_samples, bool negligible) {
  if (c.code() != "GM" || values.size() != 2) return GmDegeneracy::none;
  if (negligible) return GmDegeneracy::negligible;
  const double delta = values(0) / c.rate_hz();
  if (delta * n_samples < kRandomConstantRatio) return GmDegeneracy::random_constant;
  if (delta > kWhiteNoiseDelta) return GmDegeneracy::white_noise;
  return GmDegeneracy::none;
}

std::string describe_degeneracy(const std::string& component_name, GmDegeneracy kind, double beta,
                                double rate_hz, double n_samples) {
  const double tc = 1.0 / beta;
  switch (kind) {
    case GmDegeneracy::random_constant:
      return component_name + ": correlation time " + sci(tc) + " s ≫ record length " +
             sci(n_samples / rate_hz) +
             " s: behaves as a random constant (plus a random walk); drop it or use RW";
    case GmDegeneracy::white_noise:
      return component_name + ": correlation time " + sci(tc) + " s ≪ sampling interval " +
             sci(1.0 / rate_hz) + " s: behaves as white noise; drop it or use WN";
    case GmDegeneracy::negligible:
      return component_name +
             ": variance negligible at every fitted level (< 1e-6 of the WV); drop it";
    case GmDegeneracy::none:
      break;
  }
  return {};
}

std::vector<Absorbed> absorb_degenerate_gms(process::Model& m) {
  std::vector<Absorbed> out;
  std::size_t wn = m.size();
  for (std::size_t k = 0; k < m.size() && wn == m.size(); ++k) {
    if (m[k].code() == "WN" && m[k].has_values()) wn = k;
  }
  std::vector<bool> emptied(m.size(), false);
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (m[k].code() != "GM" || !m[k].has_values()) continue;
    Eigen::VectorXd v = m[k].values();
    std::size_t into = m.size();
    if (v(0) / m[k].rate_hz() > kWhiteNoiseDelta) {
      into = wn;
    } else {
      for (std::size_t l = 0; l < k && into == m.size(); ++l) {
        if (m[l].code() != "GM" || !m[l].has_values() || emptied[l]) continue;
        const double bl = m[l].values()(0);
        if (same_beta(v(0), bl)) into = l;
      }
    }
    if (into == m.size() || !(v(1) > kAbsorbedVariance)) continue;
    Eigen::VectorXd t = m[into].values();
    t(m[into].code() == "WN" ? 0 : 1) += v(1);
    m[into].set_values(t);
    out.push_back({k, into, v(1)});
    v(1) = kAbsorbedVariance;
    m[k].set_values(v);
    emptied[k] = true;
  }
  return out;
}

}  // namespace latent::gmwm::detail
