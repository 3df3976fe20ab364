#include "latent/statespace/process_state_space.hpp"

#include <fmt/format.h>

#include "latent/core/error.hpp"

namespace latent::statespace {

ProcessStateSpace process_state_space(const process::Model& model) {
  if (model.size() == 0)
    throw InvalidArgument("process_state_space: model has no component, expected e.g. \"RW+WN\"");
  std::vector<process::DiscreteBlock> blocks(model.size());
  ProcessStateSpace out;
  Eigen::Index n = 0;
  double r = 0.0;
  for (std::size_t k = 0; k < model.size(); ++k) {
    const process::Process& p = model[k];
    if (!p.has_values())
      throw InvalidArgument(fmt::format(
          "process_state_space: component {} ({}) has no values; expected a model with values", k,
          p.code()));
    if (p.code() == "DR") {
      out.has_drift = true;
      out.drift += p.values()[0];
      out.state_offset.push_back(-1);
      out.state_count.push_back(0);
      continue;
    }
    blocks[k] = p.discrete_block();
    r += blocks[k].R;
    const Eigen::Index nk = blocks[k].Phi.rows();
    out.state_offset.push_back(nk > 0 ? n : -1);
    out.state_count.push_back(nk);
    n += nk;
  }
  DiscreteModel& m = out.model;
  m.system.Phi = Eigen::MatrixXd::Zero(n, n);
  m.system.Q = Eigen::MatrixXd::Zero(n, n);
  m.system.H = Eigen::MatrixXd::Zero(1, n);
  m.system.R = Eigen::MatrixXd::Constant(1, 1, r);
  m.x0 = Eigen::VectorXd::Zero(n);
  m.P0 = Eigen::MatrixXd::Zero(n, n);
  m.diffuse.assign(static_cast<std::size_t>(n), false);
  for (std::size_t k = 0; k < model.size(); ++k) {
    const Eigen::Index o = out.state_offset[k], nk = out.state_count[k];
    if (nk == 0) continue;
    const process::DiscreteBlock& b = blocks[k];
    m.system.Phi.block(o, o, nk, nk) = b.Phi;
    m.system.Q.block(o, o, nk, nk) = b.Q;
    m.system.H.block(0, o, 1, nk) = b.H;
    if (b.x0.size() == nk) m.x0.segment(o, nk) = b.x0;
    m.P0.block(o, o, nk, nk) = b.P0;
    for (Eigen::Index i = 0; i < nk; ++i)
      if (static_cast<std::size_t>(i) < b.diffuse.size() && b.diffuse[static_cast<std::size_t>(i)])
        m.diffuse[static_cast<std::size_t>(o + i)] = true;
  }
  if (n == 0) {
    // Pure white noise: a zero-dimensional state is not a model the filter takes; one inert state.
    m.system.Phi = Eigen::MatrixXd::Zero(1, 1);
    m.system.Q = Eigen::MatrixXd::Zero(1, 1);
    m.system.H = Eigen::MatrixXd::Zero(1, 1);
    m.x0 = Eigen::VectorXd::Zero(1);
    m.P0 = Eigen::MatrixXd::Zero(1, 1);
    m.diffuse = {false};
  }
  return out;
}

Eigen::MatrixXd detrended_observations(std::span<const double> y, double drift) {
  Eigen::MatrixXd Z(static_cast<Eigen::Index>(y.size()), 1);
  for (std::size_t k = 0; k < y.size(); ++k)
    Z(static_cast<Eigen::Index>(k), 0) = y[k] - drift * static_cast<double>(k + 1);
  return Z;
}

FilterResult process_loglik(std::span<const double> y, const process::Model& model,
                            const FilterOptions& options) {
  const ProcessStateSpace s = process_state_space(model);
  return kalman_filter(s.model, detrended_observations(y, s.drift), options);
}

}  // namespace latent::statespace
