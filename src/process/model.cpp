// Composite model: sum of independent components (MATHS §1).
#include "latent/process/model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include <omp.h>

#include "latent/core/error.hpp"
#include "latent/core/series.hpp"

namespace latent::process {

Model::Model(const Model& other) : rate_hz_(other.rate_hz_) {
  components_.reserve(other.components_.size());
  for (const auto& c : other.components_) components_.push_back(c->clone());
}

Model& Model::operator=(const Model& other) {
  if (this != &other) {
    Model copy(other);
    *this = std::move(copy);
  }
  return *this;
}

void Model::add(std::unique_ptr<Process> p) {
  if (!p) throw InvalidArgument("Model::add: process is null; expected a process");
  p->set_rate_hz(rate_hz_);
  components_.push_back(std::move(p));
}

void Model::require_identifiable() const {
  std::map<std::string, int> count;
  for (const auto& c : components_) ++count[std::string(c->code())];
  for (const char* code : {"WN", "QN", "RW", "DR"}) {
    const int n = count[code];
    if (n > 1) {
      throw InvalidArgument("model '" + to_string() + "' is not identifiable: " + code +
                            " appears " + std::to_string(n) + " times; expected at most once");
    }
  }
}

bool Model::has_values() const {
  return std::all_of(components_.begin(), components_.end(),
                     [](const auto& c) { return c->has_values(); });
}

std::size_t Model::parameter_count() const { return parameter_offset(components_.size()); }

std::size_t Model::parameter_offset(std::size_t k) const {
  if (k > components_.size()) {
    throw InvalidArgument("Model::parameter_offset: component " + std::to_string(k) +
                          "; expected <= " + std::to_string(components_.size()));
  }
  std::size_t off = 0;
  for (std::size_t i = 0; i < k; ++i) off += components_[i]->size();
  return off;
}

Eigen::VectorXd Model::values() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(parameter_count()));
  Eigen::Index off = 0;
  for (const auto& c : components_) {
    if (!c->has_values()) {
      throw InvalidArgument("Model::values: component " + std::string(c->code()) +
                            " has no values; expected all values set");
    }
    const auto n = static_cast<Eigen::Index>(c->size());
    v.segment(off, n) = c->values();
    off += n;
  }
  return v;
}

void Model::set_values(const Eigen::VectorXd& theta) {
  if (theta.size() != static_cast<Eigen::Index>(parameter_count())) {
    throw InvalidArgument("Model::set_values: got " + std::to_string(theta.size()) +
                          " values; expected " + std::to_string(parameter_count()) +
                          " for model '" + to_string() + "'");
  }
  // Validate on copies first so that a rejected vector leaves the model unchanged.
  std::vector<std::unique_ptr<Process>> next;
  Eigen::Index off = 0;
  for (const auto& c : components_) {
    auto p = c->clone();
    const auto n = static_cast<Eigen::Index>(c->size());
    p->set_values(theta.segment(off, n));
    off += n;
    next.push_back(std::move(p));
  }
  components_ = std::move(next);
}

Eigen::VectorXd Model::to_unconstrained() const {
  Eigen::VectorXd u(static_cast<Eigen::Index>(parameter_count()));
  Eigen::Index off = 0;
  for (const auto& c : components_) {
    const auto n = static_cast<Eigen::Index>(c->size());
    u.segment(off, n) = c->to_unconstrained();
    off += n;
  }
  return u;
}

void Model::set_from_unconstrained(const Eigen::VectorXd& u) {
  if (u.size() != static_cast<Eigen::Index>(parameter_count())) {
    throw InvalidArgument("Model::set_from_unconstrained: got " + std::to_string(u.size()) +
                          " values; expected " + std::to_string(parameter_count()));
  }
  std::vector<std::unique_ptr<Process>> next;
  Eigen::Index off = 0;
  for (const auto& c : components_) {
    auto p = c->clone();
    const auto n = static_cast<Eigen::Index>(c->size());
    p->set_from_unconstrained(u.segment(off, n));
    off += n;
    next.push_back(std::move(p));
  }
  components_ = std::move(next);
}

Eigen::VectorXd Model::d_values_d_unconstrained() const {
  Eigen::VectorXd d(static_cast<Eigen::Index>(parameter_count()));
  Eigen::Index off = 0;
  for (const auto& c : components_) {
    const auto n = static_cast<Eigen::Index>(c->size());
    d.segment(off, n) = c->d_values_d_unconstrained();
    off += n;
  }
  return d;
}

std::vector<std::string> Model::parameter_names() const {
  std::map<std::string, int> total, seen;
  for (const auto& c : components_) ++total[std::string(c->code())];
  std::vector<std::string> names;
  for (const auto& c : components_) {
    const std::string code(c->code());
    std::string prefix = code;
    if (total[code] > 1) prefix += "[" + std::to_string(++seen[code]) + "]";
    for (const auto& info : c->parameter_info()) names.push_back(prefix + "." + info.name);
  }
  return names;
}

void Model::set_rate_hz(double f) {
  require_valid_rate(f, "Model rate_hz");
  for (auto& c : components_) c->set_rate_hz(f);
  rate_hz_ = f;
}

Eigen::VectorXd Model::wavelet_variance(std::span<const double> taus, Eigen::MatrixXd* J) const {
  const auto nt = static_cast<Eigen::Index>(taus.size());
  Eigen::VectorXd nu = Eigen::VectorXd::Zero(nt);
  const std::size_t p = parameter_count();
  if (J) J->setZero(nt, static_cast<Eigen::Index>(p));
  std::vector<double> g;
  for (Eigen::Index t = 0; t < nt; ++t) {
    std::size_t off = 0;
    for (const auto& c : components_) {
      g.assign(J ? c->size() : 0, 0.0);
      nu[t] += c->wavelet_variance(taus[static_cast<std::size_t>(t)], g);
      for (std::size_t i = 0; i < g.size(); ++i) (*J)(t, static_cast<Eigen::Index>(off + i)) = g[i];
      off += c->size();
    }
  }
  return nu;
}

Eigen::MatrixXd Model::wavelet_variance_components(std::span<const double> taus) const {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(taus.size()),
                      static_cast<Eigen::Index>(components_.size()));
  for (std::size_t k = 0; k < components_.size(); ++k) {
    for (std::size_t t = 0; t < taus.size(); ++t) {
      out(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(k)) =
          components_[k]->wavelet_variance(taus[t]);
    }
  }
  return out;
}

Eigen::VectorXd Model::allan_variance(std::span<const double> n, Eigen::MatrixXd* J) const {
  const auto nt = static_cast<Eigen::Index>(n.size());
  Eigen::VectorXd av = Eigen::VectorXd::Zero(nt);
  if (J) J->setZero(nt, static_cast<Eigen::Index>(parameter_count()));
  std::vector<double> g;
  for (Eigen::Index t = 0; t < nt; ++t) {
    std::size_t off = 0;
    for (const auto& c : components_) {
      g.assign(J ? c->size() : 0, 0.0);
      av[t] += c->allan_variance(n[static_cast<std::size_t>(t)], g);
      for (std::size_t i = 0; i < g.size(); ++i) (*J)(t, static_cast<Eigen::Index>(off + i)) = g[i];
      off += c->size();
    }
  }
  return av;
}

bool Model::stationary() const {
  return std::all_of(components_.begin(), components_.end(),
                     [](const auto& c) { return c->stationary(); });
}

double Model::autocovariance(std::int64_t h) const {
  double s = 0.0;
  for (const auto& c : components_) s += c->autocovariance(h);
  return s;
}

double Model::increment_autocovariance(std::int64_t h) const {
  double s = 0.0;
  for (const auto& c : components_) s += c->increment_autocovariance(h);
  return s;
}

double Model::increment_mean() const {
  double s = 0.0;
  for (const auto& c : components_) s += c->increment_mean();
  return s;
}

void Model::semivariogram(std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  std::vector<double> one(out.size());
  for (const auto& c : components_) {
    c->semivariogram(one);
    for (std::size_t h = 0; h < out.size(); ++h) out[h] += one[h];
  }
}

void Model::simulate(std::uint64_t seed, std::span<double> out,
                     std::vector<std::vector<double>>* components) const {
  for (const auto& c : components_) c->require_values("simulate");
  const std::size_t K = components_.size(), N = out.size();
  std::fill(out.begin(), out.end(), 0.0);
  // Components in parallel need one N-buffer each; allocating and zero-filling K of them (page
  // faults) and summing them afterwards cost more than the parallelism saves: WN+RW+2*GM at N = 1e7
  // took 698 ms on 2 threads against 273 ms in place on one (idle 2-core machine). So the sum is
  // simulated in place, and threads are used only when the caller keeps the components anyway.
  const bool parallel =
      components && K > 1 && omp_get_max_threads() > 1 && N >= 65536 && !omp_in_parallel();
  if (!components) {
    // Sequential: out[i] = ((0 + x0_i) + x1_i) + ..., the same sums as the parallel path.
    for (std::size_t k = 0; k < K; ++k) {
      Rng rng(seed, k);
      components_[k]->simulate_add(rng, out);
    }
    return;
  }
  std::vector<std::vector<double>> local;
  auto& bufs = components ? *components : local;
  bufs.assign(K, std::vector<double>());
  const auto sK = static_cast<long>(K);
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
  for (long k = 0; k < sK; ++k) {
    auto& b = bufs[static_cast<std::size_t>(k)];
    b.assign(N, 0.0);
    Rng rng(seed, static_cast<std::uint64_t>(k));
    components_[static_cast<std::size_t>(k)]->simulate_add(rng, b);
  }
  for (std::size_t k = 0; k < K; ++k) {
    const double* b = bufs[k].data();
    for (std::size_t i = 0; i < N; ++i) out[i] += b[i];
  }
}

std::string Model::to_string() const {
  std::string s;
  for (std::size_t k = 0; k < components_.size();) {
    const auto& c = *components_[k];
    std::size_t run = 1;
    if (!c.has_values()) {
      // Runs are capped at 64, the largest repeat count the parser accepts.
      while (run < 64 && k + run < components_.size() && !components_[k + run]->has_values() &&
             components_[k + run]->code() == c.code()) {
        ++run;
      }
    }
    if (!s.empty()) s += '+';
    if (run > 1) s += std::to_string(run) + "*";
    s += c.to_string();
    k += run;
  }
  return s;
}

std::vector<std::size_t> Model::canonical_permutation() const {
  std::vector<std::size_t> idx(components_.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  auto key_phi = [&](std::size_t k) -> double {
    const auto& c = *components_[k];
    if (!c.has_values()) return 0.0;
    if (c.code() == "AR1") return c.values()[0];
    if (c.code() == "GM") return std::exp(-c.values()[0] / c.rate_hz());
    return 0.0;
  };
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    const auto ca = components_[a]->code(), cb = components_[b]->code();
    if (ca != cb) return ca < cb;
    const bool va = components_[a]->has_values(), vb = components_[b]->has_values();
    if (va != vb) return va;  // with values first
    return va && key_phi(a) > key_phi(b);
  });
  return idx;
}

Model Model::canonical_order() const {
  Model m;
  m.rate_hz_ = rate_hz_;
  for (std::size_t k : canonical_permutation()) m.components_.push_back(components_[k]->clone());
  return m;
}

}  // namespace latent::process
