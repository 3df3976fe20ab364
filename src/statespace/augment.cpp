#include "latent/statespace/augment.hpp"

#include <fmt/format.h>

#include "latent/core/error.hpp"

namespace latent::statespace {

Augmented augment(const ContinuousModel& base, const std::vector<SensorError>& errors) {
  const ContinuousSystem& b = base.system;
  const Eigen::Index n0 = b.F.rows();
  if (n0 == 0 || b.F.cols() != n0)
    throw InvalidArgument(fmt::format(
        "augment: base F is {}x{}, expected a non-empty square matrix", b.F.rows(), b.F.cols()));
  const Eigen::MatrixXd G0 = b.G.size() == 0 ? Eigen::MatrixXd::Identity(n0, n0) : b.G;
  const Eigen::Index q0 = G0.cols();
  const Eigen::MatrixXd Qc0 = b.Qc.size() == 0 ? Eigen::MatrixXd::Zero(q0, q0) : b.Qc;
  if (Qc0.rows() != q0 || Qc0.cols() != q0)
    throw InvalidArgument(
        fmt::format("augment: base Qc is {}x{}, expected {}x{}", Qc0.rows(), Qc0.cols(), q0, q0));

  // Collect the blocks first to size the result.
  struct Part {
    process::ContinuousBlock blk;
    Eigen::Index input;
  };
  std::vector<Part> parts;
  Augmented out;
  Eigen::Index n = n0, q = q0;
  Eigen::MatrixXd white = Eigen::MatrixXd::Zero(q0, q0);
  for (std::size_t e = 0; e < errors.size(); ++e) {
    const SensorError& s = errors[e];
    if (s.input < 0 || s.input >= q0)
      throw InvalidArgument(fmt::format(
          "augment: errors[{}].input = {}, expected 0..{} (columns of G)", e, s.input, q0 - 1));
    if (!s.model.has_values())
      throw InvalidArgument(
          fmt::format("augment: errors[{}].model \"{}\" has no values", e, s.model.to_string()));
    out.channel_offset.push_back(n);
    const Eigen::Index before = n;
    for (std::size_t k = 0; k < s.model.size(); ++k) {
      process::ContinuousBlock blk = s.model[k].continuous_block();
      white(s.input, s.input) += blk.white_psd;  // WN: driving noise of PSD σ²/f (MATHS 1.3)
      n += blk.F.rows();
      q += blk.G.cols();
      if (blk.F.rows() > 0) parts.push_back({std::move(blk), s.input});
    }
    out.channel_states.push_back(n - before);
  }

  ContinuousSystem& a = out.model.system;
  a.F = Eigen::MatrixXd::Zero(n, n);
  a.G = Eigen::MatrixXd::Zero(n, q);
  a.Qc = Eigen::MatrixXd::Zero(q, q);
  a.F.topLeftCorner(n0, n0) = b.F;
  a.G.topLeftCorner(n0, q0) = G0;
  a.Qc.topLeftCorner(q0, q0) = Qc0 + white;
  if (b.L.size() != 0) {
    a.L = Eigen::MatrixXd::Zero(n, b.L.cols());
    a.L.topRows(n0) = b.L;
  }
  if (b.H.size() != 0) {
    a.H = Eigen::MatrixXd::Zero(b.H.rows(), n);
    a.H.leftCols(n0) = b.H;
  }
  a.R = b.R;
  out.model.x0 = Eigen::VectorXd::Zero(n);
  if (base.x0.size() == n0) out.model.x0.head(n0) = base.x0;
  out.model.P0 = Eigen::MatrixXd::Zero(n, n);
  if (base.P0.rows() == n0 && base.P0.cols() == n0) out.model.P0.topLeftCorner(n0, n0) = base.P0;
  out.model.diffuse.assign(static_cast<std::size_t>(n), false);
  for (std::size_t i = 0; i < base.diffuse.size() && static_cast<Eigen::Index>(i) < n0; ++i)
    out.model.diffuse[i] = base.diffuse[i];
  Eigen::Index o = n0, w = q0;
  for (const Part& p : parts) {
    const Eigen::Index nk = p.blk.F.rows(), qk = p.blk.G.cols();
    a.F.block(o, o, nk, nk) = p.blk.F;
    // The error's output H_k x_k adds to input channel `input`: F[:, k] += G0[:, input] H_k.
    a.F.block(0, o, n0, nk) += G0.col(p.input) * p.blk.H;
    if (qk > 0) {
      a.G.block(o, w, nk, qk) = p.blk.G;
      a.Qc.block(w, w, qk, qk) = p.blk.Qc;
    }
    if (p.blk.x0.size() == nk) out.model.x0.segment(o, nk) = p.blk.x0;
    if (p.blk.P0.rows() == nk) out.model.P0.block(o, o, nk, nk) = p.blk.P0;
    for (Eigen::Index i = 0; i < nk; ++i)
      if (static_cast<std::size_t>(i) < p.blk.diffuse.size())
        out.model.diffuse[static_cast<std::size_t>(o + i)] =
            p.blk.diffuse[static_cast<std::size_t>(i)];
    o += nk;
    w += qk;
  }
  return out;
}

}  // namespace latent::statespace
