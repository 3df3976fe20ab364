#pragma once
// The Earth model of the navigation module (docs/navigation.md "Frames"): the WGS-84 ellipsoid,
// its normal gravity (Somigliana, with the second-order height correction), Earth rotation and
// transport rate resolved in the local-level NED frame, radii of curvature, and the conversions
// geodetic ↔ ECEF ↔ local NED. Positions are geodetic (latitude, longitude in rad, height above
// the ellipsoid in m) unless a name says otherwise.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace latent::nav {

namespace wgs84 {
inline constexpr double a_m = 6378137.0;                    // semi-major axis
inline constexpr double f = 1.0 / 298.257223563;            // flattening
inline constexpr double b_m = a_m * (1.0 - f);              // semi-minor axis
inline constexpr double e2 = f * (2.0 - f);                 // first eccentricity squared
inline constexpr double omega_ie_rad_s = 7.292115e-5;       // Earth rotation rate
inline constexpr double gm_m3_s2 = 3.986004418e14;          // GM, atmosphere included
inline constexpr double gamma_equator_m_s2 = 9.7803253359;  // normal gravity at the equator
inline constexpr double gamma_pole_m_s2 = 9.8321849378;     // normal gravity at the poles
// Somigliana's constant k = (b γ_p − a γ_e) / (a γ_e).
inline constexpr double somigliana_k =
    (b_m * gamma_pole_m_s2 - a_m * gamma_equator_m_s2) / (a_m * gamma_equator_m_s2);
// m = ω² a² b / GM, in the height correction of normal gravity.
inline constexpr double m = omega_ie_rad_s * omega_ie_rad_s * a_m * a_m * b_m / gm_m3_s2;
}  // namespace wgs84

// Geodetic position: latitude [rad], longitude [rad], height above the ellipsoid [m].
struct Geodetic {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double h_m = 0.0;
};

// Meridian radius of curvature R_N(φ) = a(1 − e²)/(1 − e² sin²φ)^{3/2} [m].
double meridian_radius(double lat_rad);
// Transverse (prime vertical) radius of curvature R_E(φ) = a/√(1 − e² sin²φ) [m].
double transverse_radius(double lat_rad);

// Normal gravity magnitude [m/s²] (gravitation plus centrifugal, along the ellipsoid normal):
// Somigliana at the surface, γ(φ,h) = γ(φ)[1 − 2h/a (1 + f + m − 2f sin²φ) + 3h²/a²] above it
// (NIMA TR8350.2 (4-3)). Its error against the exact normal field is below
// 1e-10 + 2e-10·|h| m/s² (h in m; 2 µm/s² at 10 km; tests/nav/earth_test.cpp, GeographicLib).
double normal_gravity(double lat_rad, double h_m);
// Gravity vector in NED: [0, 0, γ(φ,h)] (the sub-µg north component of the exact normal field
// above the ellipsoid is neglected; emulation and mechanisation use the same model).
Eigen::Vector3d gravity_n(const Geodetic& p);

// Earth rotation resolved in NED: ω_ie^n = Ω [cos φ, 0, −sin φ] [rad/s].
Eigen::Vector3d omega_ie_n(double lat_rad);
// Transport rate ω_en^n = [v_E/(R_E+h), −v_N/(R_N+h), −v_E tan φ/(R_E+h)] [rad/s], v_n in NED m/s.
Eigen::Vector3d omega_en_n(const Geodetic& p, const Eigen::Vector3d& v_n);

// Geodetic → ECEF [m].
Eigen::Vector3d geodetic_to_ecef(const Geodetic& p);
// ECEF → geodetic (Bowring's start and Newton iterations on the latitude, converged to
// round-off; valid at every point but the Earth's centre).
Geodetic ecef_to_geodetic(const Eigen::Vector3d& r_e);
// C_en: the rotation that takes NED components at `p` to ECEF components.
Eigen::Matrix3d C_en(const Geodetic& p);

// Local tangent-plane NED coordinates [m] about `origin` → geodetic, and back (exact, through
// ECEF).
Geodetic ned_to_geodetic(const Eigen::Vector3d& x_ned, const Geodetic& origin);
Eigen::Vector3d geodetic_to_ned(const Geodetic& p, const Geodetic& origin);

}  // namespace latent::nav
