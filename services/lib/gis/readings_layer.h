// A session's readings as a GeoPackage (OGC 12-128r18) for QGIS and QField: one point layer,
// "readings", in the session's CRS (gis/session_crs.h, the same as the map's GeoTIFF), with
// the columns of the CSV export (each row names its person, variable and unit), times as UTC
// date-times, and the session's id, name, variable and unit also as layer metadata.
// Written by GDAL's GPKG driver.
#pragma once

#include <string>
#include <vector>

#include <bionic/msg/Measurement.h>

#include "core/status.h"
#include "gis/readings_context.h"
#include "session/session_spec.h"

namespace bionic::gis {

inline constexpr char kReadingsLayer[] = "readings";

// The file's bytes. A reading without a finite position gets an empty geometry.
StatusOr<std::string> ReadingsGeoPackage(const session::SessionSpec& spec,
                                         const std::vector<msg::Measurement>& readings,
                                         const ReadingsContext& context);

}  // namespace bionic::gis
