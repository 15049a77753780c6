// WGS84 ↔ a session's local metric frame, with GeographicLib.
//
// The local frame is GeographicLib::LocalCartesian at the grid origin (the south-west corner of
// cell (0, 0)): x east, y north, metres, on the tangent plane at the origin's height. Over a
// field of a few hundred metres the frame's distortion is far below GPS accuracy.
#pragma once

#include <GeographicLib/LocalCartesian.hpp>

namespace bionic {

struct LatLon {
  double lat_deg;  // degrees north, WGS84
  double lon_deg;  // degrees east, WGS84
};

class LocalFrame {
 public:
  LocalFrame(double origin_lat_deg, double origin_lon_deg, double origin_height_m = 0.0)
      : frame_(origin_lat_deg, origin_lon_deg, origin_height_m),
        origin_height_m_(origin_height_m) {}

  // Metres east and north of the origin.
  void ToLocal(double lat_deg, double lon_deg, double* east_m, double* north_m) const {
    double up;
    frame_.Forward(lat_deg, lon_deg, origin_height_m_, *east_m, *north_m, up);
  }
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

// True for a latitude and longitude a GPS can report.
inline bool ValidLatLon(double lat_deg, double lon_deg) {
  return lat_deg >= -90.0 && lat_deg <= 90.0 && lon_deg >= -180.0 && lon_deg <= 180.0;
}

}  // namespace bionic
