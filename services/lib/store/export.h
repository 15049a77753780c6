// Exports of a recorded session: the readings as CSV, GeoJSON (RFC 7946: WGS84 longitude,
// latitude; flat properties) or GeoPackage (gis/readings_layer.h), and the latest map as
// georeferenced rasters (gis/map_raster.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gis/map_raster.h"
#include "gis/readings_context.h"
#include "store/session_store.h"

namespace bionic::store {

StatusOr<std::string> ReadingsCsv(store::SessionStore& store, const std::string& session_id);
StatusOr<std::string> ReadingsGeoJson(store::SessionStore& store, const std::string& session_id);
StatusOr<std::string> ReadingsGeoPackage(store::SessionStore& store, const std::string& session_id);
// Each export row carries the session's name, the variable, its unit and the person's name.
using gis::ReadingsContext;

// The same from readings in hand (the gateway keeps them in memory).
std::string ReadingsCsv(const std::vector<msg::Measurement>& readings,
                        const ReadingsContext& context = {});
std::string ReadingsGeoJson(const std::vector<msg::Measurement>& readings,
                            const ReadingsContext& context = {});

// "Branch-Brook-morning_2026-12-16": a file name (no extension) from the session's name and a
// date, with only letters, digits, '-' and '_'; the session id when the name has none of them.
std::string ExportBaseName(const std::string& session_name, const std::string& session_id,
                           int64_t unix_ms);

// The latest map as a GeoTIFF or COG (gis::MapGeoTiff), and the file name it is offered under,
// "<session name>_<date>_map.tif".
struct NamedFile {
  std::string name;
  std::string bytes;
};
StatusOr<NamedFile> LatestMapGeoTiff(store::SessionStore& store, const std::string& session_id,
                                     gis::TiffLayout layout);

enum class MapFiles {
  kAsciiGrids,  // BASE.asc (estimate) and BASE_variance.asc, each with its .prj
  kAll,         // those, BASE.png (a picture of the estimate), BASE_cells.csv (x, y, lat, lon,
                // estimate, variance per cell) and BASE_map.json (which map, from how many
                // readings, kriged how)
};
// Writes the latest map's files (the grids by gis::MapAsciiGrids: the GeoTIFF's CRS, NoData at
// obstacles). Returns the files written.
StatusOr<std::vector<std::string>> WriteLatestMapRaster(store::SessionStore& store,
                                                        const std::string& session_id,
                                                        const std::string& base_path,
                                                        MapFiles files = MapFiles::kAll);

}  // namespace bionic::store
