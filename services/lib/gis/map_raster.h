// The kriged map for GIS programs, written by GDAL in the session's CRS (gis/session_crs.h):
//  - a GeoTIFF, band 1 the estimate and band 2 the kriging standard deviation, both in the
//    variable's unit, plain or cloud-optimised (COG: tiled, with overviews when large, readable
//    over HTTP range requests);
//  - ESRI ASCII grids of the estimate and of the kriging variance, each with its .prj.
// Cells outside the field (obstacles) and cells without a value are NoData, north up.
#pragma once

#include <string>

#include <bionic/msg/MapEstimate.h>

#include "core/status.h"
#include "session/session_spec.h"

namespace bionic::gis {

struct MapRasterInfo {
  std::string title;  // the session's name: the GeoTIFF's TIFFTAG_DOCUMENTNAME
  std::string variable, unit;
};

inline constexpr double kNoData = -9999.0;

enum class TiffLayout {
  kStripped,        // GDAL's default GeoTIFF, DEFLATE-compressed
  kCloudOptimized,  // GDAL's COG driver, DEFLATE-compressed
};

// The file's bytes. FailedPrecondition when the map does not match the session's grid.
StatusOr<std::string> MapGeoTiff(const session::SessionSpec& spec, const msg::MapEstimate& map,
                                 const MapRasterInfo& info,
                                 TiffLayout layout = TiffLayout::kStripped);

struct AsciiGrids {
  std::string estimate;  // .asc, the variable's unit
  std::string variance;  // .asc, the unit squared
  std::string prj;       // the CRS in ESRI's WKT, the same for both
};

// Values with 10 significant digits.
StatusOr<AsciiGrids> MapAsciiGrids(const session::SessionSpec& spec, const msg::MapEstimate& map);

}  // namespace bionic::gis
