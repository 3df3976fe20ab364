#include "degeneracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "latent/gmwm/objective.hpp"
#include "latent/process/registry.hpp"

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

Eigen::VectorXd wv_standard_errors(const variance::WaveletVariance& wv, int first, int last) {
  // Var(ν̂_j) ≈ 2ν̂²_j/η_j (MATHS 2.3), /eff for the robust WV: the inverse of the diagonal weights.
  return diagonal_weights(wv, first, last).diagonal().cwiseInverse().cwiseSqrt();
}

namespace {

// The multiple s of a unit process's WV w (s·w, least squares weighted by 1/se²) that best matches
// the component's WV g over taus, and the largest deviation |g − s·w| / se.
struct ScaledMatch {
  double scale = 0.0;
  double max_deviation = 0.0;
  double last_unit = 0.0;  // w at the last level
};
ScaledMatch scaled_match(const process::Process& c, const process::Process& unit,
                         std::span<const double> taus, const Eigen::VectorXd& se) {
  ScaledMatch out;
  const auto L = static_cast<Eigen::Index>(taus.size());
  Eigen::VectorXd g(L), w(L);
  for (Eigen::Index j = 0; j < L; ++j) {
    g(j) = c.wavelet_variance(taus[static_cast<std::size_t>(j)]);
    w(j) = unit.wavelet_variance(taus[static_cast<std::size_t>(j)]);
  }
  const Eigen::ArrayXd iv = se.array().square().inverse();
  const double den = (w.array().square() * iv).sum();
  out.scale = den > 0 ? (g.array() * w.array() * iv).sum() / den : 0.0;
  out.max_deviation = ((g - out.scale * w).array().abs() / se.array()).maxCoeff();
  if (!std::isfinite(out.max_deviation))
    out.max_deviation = std::numeric_limits<double>::infinity();
  out.last_unit = w(L - 1);
  return out;
}

std::unique_ptr<process::Process> unit_process(const char* code) {
  auto p = process::make_process(code);
  p->set_values(Eigen::VectorXd::Constant(1, 1.0));
  return p;
}

}  // namespace

WhiteNoiseEquivalent white_noise_equivalent(const process::Process& c, std::span<const double> taus,
                                            const Eigen::VectorXd& se) {
  // ν_WN(τ; σ² = 1) = 1/τ (MATHS 1.1).
  const auto m = scaled_match(c, *unit_process("WN"), taus, se);
  return {m.scale, m.max_deviation};
}

RandomWalkEquivalent random_walk_equivalent(const process::Process& c, std::span<const double> taus,
                                            const Eigen::VectorXd& se) {
  const auto m = scaled_match(c, *unit_process("RW"), taus, se);
  return {m.scale, m.max_deviation, m.scale * m.last_unit > se(se.size() - 1)};
}

namespace {

constexpr double kAr1WhitePhi = 1e-12;  // φ of an AR1 that became the white noise (|φ| ≤ 1e-9)

bool is_gm_or_ar1(const process::Process& c) {
  return (c.code() == "GM" || c.code() == "AR1") && c.size() == 2 && c.has_values();
}
// Index of the variance among the component's parameters (GM: β, σ²_gm; AR1: φ, σ²).
constexpr Eigen::Index kVar = 1;

bool emptied(const process::Process& c) {
  return is_gm_or_ar1(c) && c.values()(kVar) <= 1e3 * kAbsorbedVariance;
}
bool self_white(const process::Process& c) {
  if (!is_gm_or_ar1(c) || emptied(c)) return false;
  if (c.code() == "GM") return c.values()(0) / c.rate_hz() > kWhiteNoiseDelta;
  return std::abs(c.values()(0)) <= 1e-9;
}

}  // namespace

std::vector<Absorbed> absorb_degenerate_gms(process::Model& m, std::span<const double> taus,
                                            const Eigen::VectorXd& se) {
  std::vector<Absorbed> out;
  std::size_t wn = m.size();
  for (std::size_t k = 0; k < m.size() && wn == m.size(); ++k) {
    if (m[k].code() == "WN" && m[k].has_values()) wn = k;
  }
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (!is_gm_or_ar1(m[k]) || emptied(m[k])) continue;
    if (wn == m.size() && self_white(m[k])) continue;  // already the model's white noise
    Eigen::VectorXd v = m[k].values();
    // The same β as an earlier GM: proportional WV columns.
    std::size_t same = m.size();
    for (std::size_t l = 0; l < k && same == m.size() && m[k].code() == "GM"; ++l) {
      if (m[l].code() != "GM" || !m[l].has_values() || emptied(m[l])) continue;
      if (same_beta(v(0), m[l].values()(0))) same = l;
    }
    if (same != m.size()) {
      Eigen::VectorXd t = m[same].values();
      t(kVar) += v(kVar);
      m[same].set_values(t);
      out.push_back({k, same, v(kVar), 0.0});
      v(kVar) = kAbsorbedVariance;
      m[k].set_values(v);
      continue;
    }
    const auto eq = white_noise_equivalent(m[k], taus, se);
    // White noise that the data see (its WV above one standard error at the first level) but whose
    // correlation they do not; a component below that everywhere is negligible, not white noise.
    const bool visible = eq.variance / taus[0] > kWhiteNoiseDeviation * se(0);
    const bool white = self_white(m[k]) || (eq.max_deviation <= kWhiteNoiseDeviation && visible);
    if (!white || !(eq.variance > 0)) continue;
    if (wn != m.size()) {
      Eigen::VectorXd t = m[wn].values();
      t(0) += eq.variance;
      m[wn].set_values(t);
      out.push_back({k, wn, eq.variance, eq.max_deviation});
      v(kVar) = kAbsorbedVariance;
    } else {
      out.push_back({k, k, eq.variance, eq.max_deviation});
      v(0) = m[k].code() == "GM" ? kWhiteNoiseBetaDelta * m[k].rate_hz() : kAr1WhitePhi;
      v(kVar) = eq.variance;
    }
    m[k].set_values(v);
  }
  return out;
}

std::vector<Eigen::Index> held_parameters(const process::Model& m) {
  std::vector<Eigen::Index> out;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto off = static_cast<Eigen::Index>(m.parameter_offset(k));
    if (emptied(m[k])) {
      out.push_back(off);
      out.push_back(off + 1);
    } else if (self_white(m[k])) {
      out.push_back(off);
    }
  }
  return out;
}

}  // namespace latent::gmwm::detail
