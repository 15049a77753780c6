// WGS84 ↔ a session's local metric frame, with GeographicLib.
//
// The local frame is GeographicLib::LocalCartesian at the grid origin (the south-west corner of
// cell (0, 0)): x east, y north, metres, on the tangent plane at the origin's height. Over a
// field of a few hundred metres the frame's distortion is far below GPS accuracy.
//
// A phone's fix becomes a grid position, and a goal cell a point to walk to, through it:
//
//   const LocalFrame frame = spec.frame();  // session::SessionSpec: the config's origin
//   double east_m, north_m;
//   frame.ToLocal(fix.lat_deg(), fix.lon_deg(), &east_m, &north_m);
//   int col, row;
//   if (spec.grid.CellOf(east_m, north_m, &col, &row)) ...
//   const LatLon goal = frame.ToWgs84(spec.grid.CentreX(col), spec.grid.CentreY(row));
//
// Heights play no part: points are taken at the origin's height, and results drop theirs.
#pragma once

#include <GeographicLib/LocalCartesian.hpp>

namespace bionic {

struct LatLon {
  double lat_deg;  // degrees north, WGS84
  double lon_deg;  // degrees east, WGS84
};

// The tangent-plane frame at one origin. Its methods are const and keep no state, so one frame
// may be shared by threads.
class LocalFrame {
 public:
  // The origin in WGS84 degrees; its height in metres above the ellipsoid (0 unless known).
  LocalFrame(double origin_lat_deg, double origin_lon_deg, double origin_height_m = 0.0)
      : frame_(origin_lat_deg, origin_lon_deg, origin_height_m),
        origin_height_m_(origin_height_m) {}

  // Metres east and north of the origin, for a point taken at the origin's height.
  void ToLocal(double lat_deg, double lon_deg, double* east_m, double* north_m) const {
    double up;
    frame_.Forward(lat_deg, lon_deg, origin_height_m_, *east_m, *north_m, up);
  }
  // The inverse: the WGS84 position of a point on the tangent plane, metres from the origin.
  LatLon ToWgs84(double east_m, double north_m) const {
    LatLon p;
    double h;
    frame_.Reverse(east_m, north_m, 0.0, p.lat_deg, p.lon_deg, h);
    return p;
  }

 private:
  GeographicLib::LocalCartesian frame_;
  double origin_height_m_;
};

// True for a latitude and longitude a GPS can report: [-90, 90] and [-180, 180] degrees, bounds
// included; false for NaN.
inline bool ValidLatLon(double lat_deg, double lon_deg) {
  return lat_deg >= -90.0 && lat_deg <= 90.0 && lon_deg >= -180.0 && lon_deg <= 180.0;
}

}  // namespace bionic
