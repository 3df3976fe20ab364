// The Earth model against GeographicLib (an independent implementation of WGS-84): radii of
// curvature, normal gravity, Earth rate in NED, geodetic ↔ ECEF, at several latitudes and heights.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>

#include "latent/nav/earth.hpp"

namespace latent::nav {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
const double latitudes_deg[] = {-89.0, -60.0, -30.5, 0.0, 10.0, 46.56906655, 75.0, 89.9};
const double heights_m[] = {-100.0, 0.0, 517.891, 3000.0, 10000.0};

TEST(NavEarth, ConstantsAreWgs84) {
  EXPECT_EQ(wgs84::a_m, GeographicLib::Constants::WGS84_a());
  EXPECT_NEAR(wgs84::f, GeographicLib::Constants::WGS84_f(), 1e-18);
  EXPECT_EQ(wgs84::gm_m3_s2, GeographicLib::Constants::WGS84_GM());
  EXPECT_EQ(wgs84::omega_ie_rad_s, GeographicLib::Constants::WGS84_omega());
}

TEST(NavEarth, RadiiOfCurvatureMatchGeographicLib) {
  const GeographicLib::Ellipsoid& ell = GeographicLib::Ellipsoid::WGS84();
  for (double lat : latitudes_deg) {
    SCOPED_TRACE(lat);
    // Closed forms on both sides: agreement to a few ulp of 6.4e6 m (1e-8 m is ~10 ulp).
    EXPECT_NEAR(meridian_radius(lat * deg), ell.MeridionalCurvatureRadius(lat), 1e-8);
    EXPECT_NEAR(transverse_radius(lat * deg), ell.TransverseCurvatureRadius(lat), 1e-8);
  }
}

TEST(NavEarth, NormalGravityMatchesGeographicLib) {
  const GeographicLib::NormalGravity& ng = GeographicLib::NormalGravity::WGS84();
  for (double lat : latitudes_deg) {
    SCOPED_TRACE(lat);
    // On the ellipsoid both are Somigliana's closed form: agreement to round-off. (Our γ_e, γ_p
    // are the published 10-digit values, GeographicLib derives them from a, GM, ω, f: they agree
    // to 1e-10 m/s².)
    EXPECT_NEAR(normal_gravity(lat * deg, 0.0), ng.SurfaceGravity(lat), 2e-9);
    for (double h : heights_m) {
      SCOPED_TRACE(h);
      double gy = 0, gz = 0;
      ng.Gravity(lat, h, gy, gz);  // local east-north-up frame: gz is −(down component)
      // The height correction is the second-order expansion in h/a (NIMA TR8350.2 (4-3)): it
      // drops terms of order γ·(2|h|/a)·f² ≈ 3.4e-11·|h| m/s² per metre, with a coefficient of a
      // few (measured worst over −90…90° by 0.5°, −500…10000 m: 1.1e-10·|h|); the direction of
      // the exact field departs from the normal by |gy|/γ < 1e-5 rad (cosine effect < 1e-9·γ).
      // At the surface the published 10-digit γ_e, γ_p give 6e-11 m/s².
      const double tol = 1e-10 + 2e-10 * std::abs(h);
      EXPECT_NEAR(normal_gravity(lat * deg, h), std::hypot(gy, gz), tol);
      EXPECT_NEAR(gravity_n({lat * deg, 0.1, h}).z(), -gz, tol + 1e-9 * 9.8);
      // The neglected north component stays below 1e-4 m/s² (≈ 10 µg) up to 10 km.
      EXPECT_LT(std::abs(gy), 1e-4);
    }
  }
}

TEST(NavEarth, EarthRateInNedMatchesGeographicLibRotation) {
  const GeographicLib::Geocentric& gc = GeographicLib::Geocentric::WGS84();
  for (double lat : latitudes_deg) {
    SCOPED_TRACE(lat);
    double X, Y, Z;
    std::vector<double> M(9);  // ECEF ← ENU, row-major
    gc.Forward(lat, 7.0, 100.0, X, Y, Z, M);
    // ω_ie^e = [0, 0, Ω]; in ENU: Mᵀ ω; in NED: (N, E, D) = (y, x, −z).
    const double w = wgs84::omega_ie_rad_s;
    const double e = M[6] * w, n = M[7] * w, u = M[8] * w;
    const Eigen::Vector3d ours = omega_ie_n(lat * deg);
    // Unit vectors from trigonometry on both sides: 1e-19 rad/s is ~10 ulp of 7.3e-5.
    EXPECT_NEAR(ours.x(), n, 1e-19);
    EXPECT_NEAR(ours.y(), e, 1e-19);
    EXPECT_NEAR(ours.z(), -u, 1e-19);
  }
}

TEST(NavEarth, TransportRateIsTheRateOfTheLocalFrame) {
  // ω_en^n from the definition: the NED frame follows the position; rotate it by finite
  // differences of C_en along a 1 s straight run and compare.
  const Geodetic p{46.5 * deg, 6.5 * deg, 500.0};
  const Eigen::Vector3d v(20.0, -15.0, 3.0);
  const double dt = 1e-3;
  Geodetic q = p;
  q.lat_rad += v.x() / (meridian_radius(p.lat_rad) + p.h_m) * dt;
  q.lon_rad += v.y() / ((transverse_radius(p.lat_rad) + p.h_m) * std::cos(p.lat_rad)) * dt;
  q.h_m -= v.z() * dt;
  const Eigen::Matrix3d dC = C_en(p).transpose() * C_en(q);  // ≈ I + [ω_en^n dt]×
  const Eigen::Vector3d w((dC(2, 1) - dC(1, 2)) / 2 / dt, (dC(0, 2) - dC(2, 0)) / 2 / dt,
                          (dC(1, 0) - dC(0, 1)) / 2 / dt);
  // Forward difference: error O(|ω|² dt) ≈ 1e-17 plus round-off of C_en (1e-16/dt = 1e-13).
  EXPECT_LT((w - omega_en_n(p, v)).norm(), 1e-12);
}

TEST(NavEarth, GeodeticEcefRoundTripAndGeographicLib) {
  const GeographicLib::Geocentric& gc = GeographicLib::Geocentric::WGS84();
  for (double lat : latitudes_deg) {
    for (double h : heights_m) {
      SCOPED_TRACE(testing::Message() << lat << " " << h);
      const Geodetic p{lat * deg, -123.4 * deg, h};
      const Eigen::Vector3d r = geodetic_to_ecef(p);
      double X, Y, Z;
      gc.Forward(lat, -123.4, h, X, Y, Z);
      // |r| ≈ 6.4e6 m: 1e-8 m is a few ulp.
      EXPECT_NEAR(r.x(), X, 1e-8);
      EXPECT_NEAR(r.y(), Y, 1e-8);
      EXPECT_NEAR(r.z(), Z, 1e-8);
      const Geodetic back = ecef_to_geodetic(r);
      double lat2, lon2, h2;
      gc.Reverse(X, Y, Z, lat2, lon2, h2);
      // 1e-14 rad is 6e-8 m on the ground; heights to 1e-8 m (round-off of 6.4e6).
      EXPECT_NEAR(back.lat_rad, lat * deg, 1e-14);
      EXPECT_NEAR(back.lon_rad, -123.4 * deg, 1e-14);
      EXPECT_NEAR(back.h_m, h, 1e-8);
      EXPECT_NEAR(back.lat_rad, lat2 * deg, 1e-14);
      EXPECT_NEAR(back.h_m, h2, 1e-8);
    }
  }
}

TEST(NavEarth, NedTangentPlaneRoundTrip) {
  const Geodetic o{46.56906655 * deg, 6.54108161 * deg, 517.891};
  const Eigen::Vector3d x(1234.5, -678.9, -100.25);
  const Geodetic p = ned_to_geodetic(x, o);
  EXPECT_LT((geodetic_to_ned(p, o) - x).norm(), 1e-8);
  // Down is along the origin's normal: a point straight above has the origin's lat/lon.
  const Geodetic up = ned_to_geodetic(Eigen::Vector3d(0, 0, -1000), o);
  EXPECT_NEAR(up.lat_rad, o.lat_rad, 1e-15);
  EXPECT_NEAR(up.h_m, o.h_m + 1000, 1e-8);
}

}  // namespace
}  // namespace latent::nav
