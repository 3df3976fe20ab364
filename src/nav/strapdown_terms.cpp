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

namespace {

double lat_rate(const Geodetic& p, const Eigen::Vector3d& v) {
  return v.x() / (meridian_radius(p.lat_rad) + p.h_m);
}
double lon_rate(const Geodetic& p, const Eigen::Vector3d& v) {
  return v.y() / ((transverse_radius(p.lat_rad) + p.h_m) * std::cos(p.lat_rad));
}

}  // namespace

Geodetic position_update(const Geodetic* p_prev, const Eigen::Vector3d* v_prev, double dt_prev,
                         const Geodetic& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_next,
                         double dt) {
  // step(y, ẏ_{k−1}, ẏ_k, ẏ_{k+1}) → y_{k+1}.
  const double r = p_prev != nullptr ? dt / dt_prev : 0.0;
  const auto step = [&](double y_prev, double y, double m_prev, double m, double m_next) {
    if (p_prev == nullptr) return y + 0.5 * dt * (m + m_next);
    return y + dt / 3.0 * (r * (m_prev + 2.0 * m) + 2.0 * m + m_next) - r * r * (y - y_prev);
  };
  const Geodetic pp = p_prev != nullptr ? *p_prev : p;
  const Eigen::Vector3d vp = v_prev != nullptr ? *v_prev : v;
  Geodetic q;
  q.h_m = step(pp.h_m, p.h_m, -vp.z(), -v.z(), -v_next.z());
  const double lat_m_prev = lat_rate(pp, vp), lat_m = lat_rate(p, v);
  q.lat_rad = p.lat_rad + dt * lat_m;
  q.lon_rad = p.lon_rad;
  // The contraction factor of the fixed point is ½Δt·|∂ẏ/∂φ| < 1e-8: three passes reach
  // round-off.
  for (int i = 0; i < 3; ++i)
    q.lat_rad = step(pp.lat_rad, p.lat_rad, lat_m_prev, lat_m, lat_rate(q, v_next));
  q.lon_rad = step(pp.lon_rad, p.lon_rad, lon_rate(pp, vp), lon_rate(p, v), lon_rate(q, v_next));
  return q;
}

Eigen::Vector3d frame_rotation(const Geodetic& p, const Eigen::Vector3d& v, const Geodetic& p_next,
                               const Eigen::Vector3d& v_next, double dt) {
  const Eigen::Vector3d w0 = omega_ie_n(p.lat_rad) + omega_en_n(p, v);
  const Eigen::Vector3d w1 = omega_ie_n(p_next.lat_rad) + omega_en_n(p_next, v_next);
  return 0.5 * (w0 + w1) * dt;
}

}  // namespace latent::nav::detail
