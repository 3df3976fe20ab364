#include "statespace/start_values.hpp"

#include <cmath>

namespace latent::statespace::detail {

SeriesMoments moments(std::span<const double> y) {
  SeriesMoments m;
  double sty = 0, stt = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (std::isnan(y[k])) continue;
    const double t = static_cast<double>(k + 1);
    sty += t * y[k];
    stt += t * t;
  }
  m.slope = stt > 0 ? sty / stt : 0.0;
  m.sum_t2 = stt > 0 ? stt : 1.0;
  double s = 0, ss = 0, n = 0, ds = 0, dss = 0, dn = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (std::isnan(y[k])) continue;
    const double r = y[k] - m.slope * static_cast<double>(k + 1);
    s += r, ss += r * r, n += 1;
    if (k > 0 && !std::isnan(y[k - 1])) {
      const double d = y[k] - y[k - 1];
      ds += d, dss += d * d, dn += 1;
    }
  }
  if (n > 1) m.var_y = std::max((ss - s * s / n) / (n - 1), 1e-300);
  if (dn > 1) m.var_diff = std::max((dss - ds * ds / dn) / (dn - 1), 1e-300);
  return m;
}

process::Model with_start_values(const process::Model& model, const SeriesMoments& m) {
  process::Model out = model;
  if (out.has_values()) return out;
  int ar = 0;
  const double phis[] = {0.5, 0.9, 0.99, 0.1, 0.999};
  for (std::size_t k = 0; k < out.size(); ++k) {
    process::Process& p = out[k];
    if (p.has_values()) continue;
    const std::string_view c = p.code();
    Eigen::VectorXd v(static_cast<Eigen::Index>(p.size()));
    if (c == "WN") {
      v << m.var_diff / 4;  // differences of WN have twice its variance; leave room for others
    } else if (c == "RW") {
      v << m.var_diff / 4;
    } else if (c == "QN") {
      v << m.var_diff / 8;
    } else if (c == "DR") {
      v << m.slope;
    } else if (c == "AR1") {
      const double phi = phis[ar++ % 5];
      v << phi, m.var_y / 2 * (1 - phi * phi);
    } else if (c == "GM") {
      const double phi = phis[ar++ % 5];
      v << -std::log(phi) * out.rate_hz(), m.var_y / 2;
    } else {
      // Other codes: a neutral point of their domains (correlations 0.3, positives var_y / 2).
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto d = p.domain(i);
        v[static_cast<Eigen::Index>(i)] =
            d == process::Domain::correlation || d == process::Domain::unit ? 0.3
            : d == process::Domain::real                                    ? 0.0
                                                                            : m.var_y / 2;
      }
    }
    p.set_values(v);
  }
  return out;
}

}  // namespace latent::statespace::detail
