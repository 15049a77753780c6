// The kriged map as a GeoTIFF for GIS programs: band 1 the estimate, band 2 the kriging
// standard deviation, both in the variable's unit, cells outside the field (obstacles) as
// NoData, in the session's local projection (azimuthal equidistant centred on the grid's
// south-west corner, as the ASCII grid exports: it matches the local frame to well under a
// millimetre over a field), so that QGIS puts it at the right place. Written by GDAL.
#pragma once

#include <string>

#include <bionic/msg/MapEstimate.h>

#include "core/status.h"
#include "session/session_spec.h"

namespace bionic::gateway {

struct GeoTiffInfo {
  std::string title;  // session name, kept as TIFFTAG_DOCUMENTNAME
  std::string variable, unit;
};

inline constexpr double kGeoTiffNoData = -9999.0;

// The file's bytes.
StatusOr<std::string> MapGeoTiff(const session::SessionSpec& spec, const msg::MapEstimate& map,
                                 const GeoTiffInfo& info);

}  // namespace bionic::gateway
