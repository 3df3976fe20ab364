#include "strapdown_terms.hpp"

#include <cmath>

namespace latent::nav::detail {

MidTerms mid_terms(const Geodetic& p_prev, const Eigen::Vector3d& v_prev, double dt_prev,
                   bool has_prev, const Geodetic& p, const Eigen::Vector3d& v, double dt) {
  const double r = has_prev ? 0.5 * dt / dt_prev : 0.0;
  Geodetic pm = p;
  Eigen::Vector3d vm = v;
  if (has_prev) {
    pm.lat_rad = p.lat_rad + r * (p.lat_rad - p_prev.lat_rad);
    pm.lon_rad = p.lon_rad + r * (p.lon_rad - p_prev.lon_rad);
    pm.h_m = p.h_m + r * (p.h_m - p_prev.h_m);
    vm = v + r * (v - v_prev);
  }
  const Eigen::Vector3d w_ie = omega_ie_n(pm.lat_rad);
  const Eigen::Vector3d w_en = omega_en_n(pm, vm);
  MidTerms t;
  t.zeta_n = (w_ie + w_en) * dt;
  t.dv_gc_n = (gravity_n(pm) - (2.0 * w_ie + w_en).cross(vm)) * dt;
  return t;
}

Geodetic position_update(const Geodetic& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_next,
                         double dt) {
  Geodetic q;
  q.h_m = p.h_m - 0.5 * dt * (v.z() + v_next.z());
  const double lat_rate = v.x() / (meridian_radius(p.lat_rad) + p.h_m);
  q.lat_rad = p.lat_rad + dt * lat_rate;
  // Fixed point on φ⁺ = φ + ½Δt(v_N/(R_N(φ)+h) + v_N⁺/(R_N(φ⁺)+h⁺)): the contraction factor is
  // ½Δt·|∂(v_N/(R_N+h))/∂φ| < 1e-8, three passes reach round-off.
  for (int i = 0; i < 3; ++i)
    q.lat_rad =
        p.lat_rad + 0.5 * dt * (lat_rate + v_next.x() / (meridian_radius(q.lat_rad) + q.h_m));
  const double lon_rate = v.y() / ((transverse_radius(p.lat_rad) + p.h_m) * std::cos(p.lat_rad));
  const double lon_rate_next =
      v_next.y() / ((transverse_radius(q.lat_rad) + q.h_m) * std::cos(q.lat_rad));
  q.lon_rad = p.lon_rad + 0.5 * dt * (lon_rate + lon_rate_next);
  return q;
}

Eigen::Vector3d frame_rotation(const Geodetic& p, const Eigen::Vector3d& v, const Geodetic& p_next,
                               const Eigen::Vector3d& v_next, double dt) {
  const Eigen::Vector3d w0 = omega_ie_n(p.lat_rad) + omega_en_n(p, v);
  const Eigen::Vector3d w1 = omega_ie_n(p_next.lat_rad) + omega_en_n(p_next, v_next);
  return 0.5 * (w0 + w1) * dt;
}

}  // namespace latent::nav::detail
