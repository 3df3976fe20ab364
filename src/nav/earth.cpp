#include "latent/nav/earth.hpp"

#include <cmath>

namespace latent::nav {

double meridian_radius(double lat_rad) {
  const double s = std::sin(lat_rad);
  const double d = 1.0 - wgs84::e2 * s * s;
  return wgs84::a_m * (1.0 - wgs84::e2) / (d * std::sqrt(d));
}

double transverse_radius(double lat_rad) {
  const double s = std::sin(lat_rad);
  return wgs84::a_m / std::sqrt(1.0 - wgs84::e2 * s * s);
}

double normal_gravity(double lat_rad, double h_m) {
  using namespace wgs84;
  const double s2 = std::sin(lat_rad) * std::sin(lat_rad);
  const double surface = gamma_equator_m_s2 * (1.0 + somigliana_k * s2) / std::sqrt(1.0 - e2 * s2);
  const double ha = h_m / a_m;
  return surface * (1.0 - 2.0 * ha * (1.0 + f + m - 2.0 * f * s2) + 3.0 * ha * ha);
}

Eigen::Vector3d gravity_n(const Geodetic& p) {
  return {0.0, 0.0, normal_gravity(p.lat_rad, p.h_m)};
}

Eigen::Vector3d omega_ie_n(double lat_rad) {
  return {wgs84::omega_ie_rad_s * std::cos(lat_rad), 0.0,
          -wgs84::omega_ie_rad_s * std::sin(lat_rad)};
}

Eigen::Vector3d omega_en_n(const Geodetic& p, const Eigen::Vector3d& v_n) {
  const double re_h = transverse_radius(p.lat_rad) + p.h_m;
  const double rn_h = meridian_radius(p.lat_rad) + p.h_m;
  return {v_n.y() / re_h, -v_n.x() / rn_h, -v_n.y() * std::tan(p.lat_rad) / re_h};
}

Eigen::Vector3d geodetic_to_ecef(const Geodetic& p) {
  const double n = transverse_radius(p.lat_rad);
  const double cl = std::cos(p.lat_rad);
  const double sl = std::sin(p.lat_rad);
  return {(n + p.h_m) * cl * std::cos(p.lon_rad), (n + p.h_m) * cl * std::sin(p.lon_rad),
          (n * (1.0 - wgs84::e2) + p.h_m) * sl};
}

Geodetic ecef_to_geodetic(const Eigen::Vector3d& r_e) {
  using namespace wgs84;
  const double p = std::hypot(r_e.x(), r_e.y());
  const double z = r_e.z();
  Geodetic g;
  g.lon_rad = std::atan2(r_e.y(), r_e.x());
  // Bowring's parametric-latitude start, then the fixed point φ = atan2(z + e² N sin φ, p), whose
  // contraction factor is about e² (< 0.007): eight passes reach round-off from Bowring's start.
  const double ep2 = e2 / (1.0 - e2);
  const double beta = std::atan2(z * a_m, p * b_m);
  double lat = std::atan2(z + ep2 * b_m * std::pow(std::sin(beta), 3),
                          p - e2 * a_m * std::pow(std::cos(beta), 3));
  for (int i = 0; i < 10; ++i) {
    const double n = transverse_radius(lat);
    const double next = std::atan2(z + e2 * n * std::sin(lat), p);
    if (next == lat) break;
    lat = next;
  }
  g.lat_rad = lat;
  const double sl = std::sin(lat);
  // h along the normal, valid at the poles too (no division by cos φ).
  g.h_m = p * std::cos(lat) + z * sl - a_m * std::sqrt(1.0 - e2 * sl * sl);
  return g;
}

Eigen::Matrix3d C_en(const Geodetic& p) {
  const double sl = std::sin(p.lat_rad), cl = std::cos(p.lat_rad);
  const double so = std::sin(p.lon_rad), co = std::cos(p.lon_rad);
  Eigen::Matrix3d c;
  // Columns: north, east, down unit vectors in ECEF.
  c << -sl * co, -so, -cl * co,  //
      -sl * so, co, -cl * so,    //
      cl, 0.0, -sl;
  return c;
}

Geodetic ned_to_geodetic(const Eigen::Vector3d& x_ned, const Geodetic& origin) {
  return ecef_to_geodetic(geodetic_to_ecef(origin) + C_en(origin) * x_ned);
}

Eigen::Vector3d geodetic_to_ned(const Geodetic& p, const Geodetic& origin) {
  return C_en(origin).transpose() * (geodetic_to_ecef(p) - geodetic_to_ecef(origin));
}

}  // namespace latent::nav
