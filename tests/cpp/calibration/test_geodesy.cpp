// Sites in one ENU frame: LocalCartesian conversion and meridian convergence, checked against an
// independent geodesic computation (GeographicLib::Geodesic azimuths on the ellipsoid).
#include <gtest/gtest.h>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/geodesy.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;

namespace {

// A network about 10 km wide around Gdansk (54.4 N): the convergence between its ends is
// dlon * sin(lat) ~ 0.125 deg, far above the test tolerance.
struct Network {
  Eigen::VectorXd lat{{54.35, 54.39, 54.33, 54.41}};
  Eigen::VectorXd lon{{18.60, 18.68, 18.75, 18.52}};
  Eigen::VectorXd h{{10.0, 35.0, 5.0, 60.0}};
};

}  // namespace

TEST(Geodesy, OriginIsZeroAndPositionsMatchLocalCartesian) {
  const Network net;
  const fc::EnuSites s = fc::geodetic_to_enu(net.lat, net.lon, net.h, 0);
  EXPECT_LT(s.enu_m.row(0).norm(), 1e-9);
  EXPECT_NEAR(s.north_offset_rad[0], 0.0, 1e-15);
  // Round trip through LocalCartesian::Reverse, and the horizontal distance vs the geodesic one.
  const GeographicLib::LocalCartesian lc(net.lat[0], net.lon[0], net.h[0]);
  const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
  for (int i = 1; i < 4; ++i) {
    double lat, lon, h;
    lc.Reverse(s.enu_m(i, 0), s.enu_m(i, 1), s.enu_m(i, 2), lat, lon, h);
    EXPECT_NEAR(lat, net.lat[i], 1e-11);
    EXPECT_NEAR(lon, net.lon[i], 1e-11);
    EXPECT_NEAR(h, net.h[i], 1e-6);
    double s12;
    g.Inverse(net.lat[0], net.lon[0], net.lat[i], net.lon[i], s12);
    // A chord in a tangent plane vs the arc: differs by ~ d^3 / R^2 and the height terms.
    EXPECT_NEAR(s.enu_m.row(i).head<2>().norm(), s12, 0.05 + 1e-3 * std::abs(net.h[i] - net.h[0]));
  }
}

TEST(Geodesy, OriginIndexMovesTheFrame) {
  const Network net;
  const fc::EnuSites a = fc::geodetic_to_enu(net.lat, net.lon, net.h, 2);
  EXPECT_LT(a.enu_m.row(2).norm(), 1e-9);
  EXPECT_NEAR(a.north_offset_rad[2], 0.0, 1e-15);
}

// A radar at site i measures a geodesic azimuth from its own true north. In the common frame the
// bearing is atan2(de, dn); the model says: geodesic azimuth = bearing in frame - north_offset.
TEST(Geodesy, NorthOffsetMatchesGeodesicAzimuths) {
  const Network net;
  const fc::EnuSites s = fc::geodetic_to_enu(net.lat, net.lon, net.h, 0);
  const GeographicLib::LocalCartesian lc(net.lat[0], net.lon[0], net.h[0]);
  const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
  double worst_without_offset = 0.0;
  for (int i = 0; i < 4; ++i) {
    // Convergence is about dlon * sin(lat) (the textbook approximation).
    EXPECT_NEAR(s.north_offset_rad[i],
                -deg_to_rad(net.lon[i] - net.lon[0]) * std::sin(deg_to_rad(net.lat[i])), 3e-5);
    // Targets 0.5-2.5 km from the site in 8 directions (drone height 20 m above the site).
    for (int k = 0; k < 8; ++k) {
      const double azi = 45.0 * k + 10.0, dist = 500.0 + 250.0 * k;
      double lat2, lon2;
      g.Direct(net.lat[i], net.lon[i], azi, dist, lat2, lon2);
      double x, y, z;
      lc.Forward(lat2, lon2, net.h[i] + 20.0, x, y, z);
      const double bearing = fmcwnet::azimuth_of(x - s.enu_m(i, 0), y - s.enu_m(i, 1));
      const double model = fmcwnet::wrap_angle(bearing - s.north_offset_rad[i]);
      // What the 2D frame leaves out: the frame's horizon is tilted by theta = (distance of the
      // site from the origin) / R at the site, so the drone's height above the site's horizon
      // (20 m + d^2 / 2R) leaks into the frame's east/north by ~ h * theta: ~ h * theta / d rad.
      const double theta = s.enu_m.row(i).head<2>().norm() / 6.371e6;
      const double tol = 2e-6 + (20.0 + dist * dist / 1.27e7) * theta / dist;
      EXPECT_NEAR(fmcwnet::wrap_angle(model - deg_to_rad(azi)), 0.0, tol)
          << "site " << i << " direction " << k;
      worst_without_offset =
          std::max(worst_without_offset, std::abs(fmcwnet::wrap_angle(bearing - deg_to_rad(azi))));
    }
  }
  EXPECT_GT(worst_without_offset, 1e-3);  // the correction matters at this network size
}

TEST(Geodesy, SitesFromGeodeticKeepTheHeightDatum) {
  const Network net;
  const auto sites = fc::sites_from_geodetic({"A", "B", "C", "D"}, net.lat, net.lon, net.h, 0);
  ASSERT_EQ(sites.size(), 4u);
  EXPECT_EQ(sites[1].id, "B");
  EXPECT_DOUBLE_EQ(sites[1].height_m, 35.0);
}

TEST(Geodesy, BadInputNamesTheField) {
  const Network net;
  Eigen::VectorXd lat = net.lat;
  lat[2] = std::nan("");
  EXPECT_THROW(
      {
        try {
          fc::geodetic_to_enu(lat, net.lon, net.h, 0);
        } catch (const fmcwnet::InvalidInput& e) {
          EXPECT_EQ(e.source(), "sites");
          EXPECT_EQ(e.index(), 2);
          EXPECT_EQ(e.field(), "lat_deg");
          throw;
        }
      },
      fmcwnet::InvalidInput);
  EXPECT_THROW(fc::geodetic_to_enu(net.lat, net.lon, net.h, 4), fmcwnet::InvalidInput);
  EXPECT_THROW(fc::geodetic_to_enu(net.lat, net.lon.head(3), net.h, 0), fmcwnet::InvalidInput);
}

// A network 9 km wide at 60 N (convergence across it ~0.14 deg): plots computed independently on
// the ellipsoid (geodesic azimuths from each site's true north, ECEF slant ranges) for a drone 20 m
// above the sites' ellipsoidal height, seen by 2-3 radars at a time. The calibration, using the
// sites' north offsets, recovers the biases; the remaining error is the frame's tilt leakage
// (~ h * theta / d < 2e-5 rad), while ignoring the convergence errs by up to ~2e-3 rad.
TEST(Geodesy, WideNetworkCalibratesWithConvergence) {
  const double lat0 = 60.0, lon0 = 10.0, h_site = 50.0, h_drone = 70.0;
  const GeographicLib::LocalCartesian lc(lat0, lon0, h_site);
  const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
  const GeographicLib::Geocentric& ecef = GeographicLib::Geocentric::WGS84();
  const double east[] = {0.0, 3000.0, 6000.0, 9000.0}, north[] = {0.0, 800.0, 0.0, 800.0};
  Eigen::VectorXd lat(4), lon(4), h(4), bias(4);
  for (int i = 0; i < 4; ++i) {
    double z;
    lc.Reverse(east[i], north[i], 0.0, lat[i], lon[i], z);
    h[i] = h_site;
    bias[i] = deg_to_rad(-9.0 + 6.0 * i);
  }
  std::vector<fc::RadarSite> sites = fc::sites_from_geodetic({}, lat, lon, h, 0);
  std::vector<fc::Plot> plots;
  const double legs[][4] = {{500.0, 1600.0, 8500.0, 1600.0}, {8500.0, -700.0, 500.0, -700.0}};
  double t = 0.0;
  for (const auto& leg : legs) {
    for (double s = 0.0; s <= 1.0; s += 10.0 / 8000.0, t += 1.0) {  // 10 m/s, 1 Hz
      double dlat, dlon, dz;
      lc.Reverse(leg[0] + s * (leg[2] - leg[0]), leg[1] + s * (leg[3] - leg[1]), 20.0, dlat, dlon,
                 dz);
      double xd, yd, zd;
      ecef.Forward(dlat, dlon, h_drone, xd, yd, zd);
      for (int i = 0; i < 4; ++i) {
        double xs, ys, zs, s12, azi1, azi2;
        ecef.Forward(lat[i], lon[i], h[i], xs, ys, zs);
        const double range =
            std::sqrt((xd - xs) * (xd - xs) + (yd - ys) * (yd - ys) + (zd - zs) * (zd - zs));
        if (range > 2500.0) continue;
        g.Inverse(lat[i], lon[i], dlat, dlon, s12, azi1, azi2);
        fc::Plot p;
        p.time_s = t;
        p.radar = i;
        p.range_m = range;
        p.azimuth_rad = fmcwnet::wrap_angle(deg_to_rad(azi1) + bias[i]);
        plots.push_back(p);
      }
    }
  }
  fc::CalibrationOptions o;
  o.min_radars = 2;
  o.drone_height_m = h_drone;  // ellipsoidal, the sites' height_m datum
  o.convergence_m = 1e-6;
  const fc::CalibrationResult r = fc::calibrate(sites, plots, o);
  double worst_without = 0.0;
  for (auto& s : sites) s.north_offset_rad = 0.0;
  const fc::CalibrationResult r0 = fc::calibrate(sites, plots, o);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(r.radars[std::size_t(i)].epochs_used, 100) << i;
    EXPECT_NEAR(r.radars[std::size_t(i)].bias_rad, bias[i], 2e-5) << "radar " << i;
    worst_without = std::max(worst_without, std::abs(r0.radars[std::size_t(i)].bias_rad - bias[i]));
  }
  EXPECT_GT(worst_without, 1e-3);
  std::set<int> references(r.epoch_reference_radar.begin(), r.epoch_reference_radar.end());
  EXPECT_GE(references.size(), 2u);  // each part of the network calibrates on its own epochs
}

TEST(Geodesy, EnuToGeodeticInvertsTheFrame) {
  Eigen::VectorXd lat(3), lon(3), h(3);
  lat << 52.2297, 52.2400, 52.2150;
  lon << 21.0122, 21.0400, 21.0300;
  h << 110.0, 95.0, 130.0;
  const fc::EnuSites s = fc::geodetic_to_enu(lat, lon, h, 0);
  const Eigen::Matrix<double, Eigen::Dynamic, 3> back =
      fc::enu_to_geodetic(lat[0], lon[0], h[0], s.enu_m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(back(i, 0), lat[i], 1e-11) << i;  // 1e-11 deg ~ 1 um
    EXPECT_NEAR(back(i, 1), lon[i], 1e-11) << i;
    EXPECT_NEAR(back(i, 2), h[i], 1e-6) << i;
  }
  Eigen::Matrix<double, Eigen::Dynamic, 3> bad(1, 3);
  bad << 0.0, fc::kNaN, 0.0;
  EXPECT_THROW(fc::enu_to_geodetic(lat[0], lon[0], h[0], bad), fmcwnet::InvalidInput);
}
