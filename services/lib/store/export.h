// Exports of a recorded session: the readings as CSV or GeoJSON (RFC 7946: WGS84 longitude,
// latitude; flat properties), and the latest map as a georeferenced raster.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "store/session_store.h"

namespace bionic::store {

StatusOr<std::string> ReadingsCsv(store::SessionStore& store, const std::string& session_id);
StatusOr<std::string> ReadingsGeoJson(store::SessionStore& store, const std::string& session_id);
// What a reading means outside the system: the session's name, the variable and its unit,
// and each person's name (agent id → display name). Exports carry them in every row, so a
// table opened alone in a spreadsheet or QGIS says what it holds.
struct ReadingsContext {
  std::string session_name, variable, unit;
  std::map<std::string, std::string> person;
};

// The same from readings in hand (the gateway keeps them in memory).
std::string ReadingsCsv(const std::vector<msg::Measurement>& readings,
                        const ReadingsContext& context = {});
std::string ReadingsGeoJson(const std::vector<msg::Measurement>& readings,
                            const ReadingsContext& context = {});

// "Branch-Brook-morning_2026-12-16": a file name (no extension) from the session's name and a
// date, with only letters, digits, '-' and '_'; the session id when the name has none of them.
std::string ExportBaseName(const std::string& session_name, const std::string& session_id,
                           int64_t unix_ms);

// Writes BASE.asc (estimate) and BASE_variance.asc as ESRI ASCII grids in the session's local
// frame, a .prj beside each (an azimuthal equidistant projection centred on the grid origin,
// which matches the local frame to well under a millimetre over a field), BASE.png (a picture
// of the estimate) and BASE_cells.csv (x, y, lat, lon, estimate, variance per cell).
// Returns the files written.
StatusOr<std::vector<std::string>> WriteLatestMapRaster(store::SessionStore& store,
                                                        const std::string& session_id,
                                                        const std::string& base_path);

}  // namespace bionic::store
