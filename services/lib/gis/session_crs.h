// The one coordinate reference system of a session's exports: an azimuthal equidistant
// projection on WGS84 centred on the grid's south-west corner, whose metres east and north are
// the session's local frame (they agree to well under a millimetre over a field). The GeoTIFF,
// the ASCII grids and the GeoPackage all take it from here, so a GIS overlays them exactly.
#pragma once

#include <ogr_spatialref.h>

#include <string>

#include "session/session_spec.h"

namespace bionic::gis {

// Axis order east, north (x, y) for the projection and longitude, latitude for WGS84, as GIS
// files store them, whatever the authority says.
OGRSpatialReference SessionCrs(const session::SessionSpec& spec);
OGRSpatialReference Wgs84();

}  // namespace bionic::gis
