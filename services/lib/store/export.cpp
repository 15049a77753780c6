#include "store/export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/geo.h"
#include "core/png_image.h"
#include "geostat/local_kriging.h"
#include "gis/readings_layer.h"
#include "session/session_spec.h"

namespace bionic::store {
namespace {

std::string Iso8601(int64_t unix_ms) {
  const std::time_t seconds = static_cast<std::time_t>(unix_ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buffer, static_cast<int>(unix_ms % 1000));
  return out;
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// RFC 4180 quoting, and no formulas: a spreadsheet runs a cell that starts with = + - @ (or a
// tab or CR before one), so such a text gets a leading apostrophe, which shows as text.
std::string CsvField(const std::string& s) {
  std::string text = s;
  if (!text.empty() && std::string("=+-@\t\r").find(text[0]) != std::string::npos) {
    text = "'" + text;
  }
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

nlohmann::json OrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

StatusOr<session::SessionSpec> SpecOf(store::SessionStore& store, const std::string& id) {
  auto config = store.Session(id);
  if (!config.ok()) return config.status();
  if (!config->has_value()) return Status::NotFound("no session '" + id + "' in the store");
  return session::SpecFromConfig(**config);
}

}  // namespace

std::string ExportBaseName(const std::string& session_name, const std::string& session_id,
                           int64_t unix_ms) {
  std::string base;
  for (char ch : session_name) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || ch == '-' || ch == '_') {
      base += ch;
    } else if (!base.empty() && base.back() != '-') {
      base += '-';  // spaces, commas, accents' bytes…: one dash
    }
  }
  while (!base.empty() && base.back() == '-') base.pop_back();
  if (base.empty()) base = session_id;
  if (base.size() > 60) base.resize(60);
  return base + "_" + Iso8601(unix_ms).substr(0, 10);
}

std::string ReadingsCsv(const std::vector<msg::Measurement>& readings,
                        const ReadingsContext& context) {
  std::ostringstream csv;
  csv << "session_id,measurement_id,agent_id,agent_seq,taken_utc,lat_deg,lon_deg,accuracy_m,"
         "east_m,north_m,col,row,value,vwc_m3m3,temperature_c,ec_us_cm,sensor_id,source,"
         "session_name,person,variable,unit\n";
  for (const msg::Measurement& m : readings) {
    csv << CsvField(m.session_id()) << ',' << CsvField(m.measurement_id()) << ','
        << CsvField(m.agent_id()) << ',' << m.agent_seq() << ',' << Iso8601(m.taken_unix_ms())
        << ',' << Num(m.fix().lat_deg()) << ',' << Num(m.fix().lon_deg()) << ','
        << Num(m.fix().accuracy_m()) << ',' << Num(m.position().east_m()) << ','
        << Num(m.position().north_m()) << ',' << m.position().col() << ',' << m.position().row()
        << ',' << Num(m.value()) << ',' << Num(m.vwc_m3m3()) << ',' << Num(m.temperature_c()) << ','
        << Num(m.ec_us_cm()) << ',' << CsvField(m.sensor_id()) << ',' << CsvField(m.source()) << ','
        << CsvField(context.session_name) << ',' << CsvField(context.PersonOf(m.agent_id())) << ','
        << CsvField(context.variable) << ',' << CsvField(context.unit) << '\n';
  }
  return csv.str();
}

std::string ReadingsGeoJson(const std::vector<msg::Measurement>& readings,
                            const ReadingsContext& context) {
  nlohmann::json features = nlohmann::json::array();
  for (const msg::Measurement& m : readings) {
    features.push_back(
        {{"type", "Feature"},
         {"geometry", {{"type", "Point"}, {"coordinates", {m.fix().lon_deg(), m.fix().lat_deg()}}}},
         {"properties",
          {{"session_id", m.session_id()},
           {"measurement_id", m.measurement_id()},
           {"agent_id", m.agent_id()},
           {"agent_seq", m.agent_seq()},
           {"taken_utc", Iso8601(m.taken_unix_ms())},
           {"accuracy_m", OrNull(m.fix().accuracy_m())},
           {"col", m.position().col()},
           {"row", m.position().row()},
           {"value", OrNull(m.value())},
           {"vwc_m3m3", OrNull(m.vwc_m3m3())},
           {"temperature_c", OrNull(m.temperature_c())},
           {"ec_us_cm", OrNull(m.ec_us_cm())},
           {"sensor_id", m.sensor_id()},
           {"source", m.source()},
           {"session_name", context.session_name},
           {"person", context.PersonOf(m.agent_id())},
           {"variable", context.variable},
           {"unit", context.unit}}}});
  }
  const nlohmann::json collection = {{"type", "FeatureCollection"}, {"features", features}};
  return collection.dump() + "\n";
}

namespace {

StatusOr<std::vector<msg::Measurement>> StoredReadings(store::SessionStore& store,
                                                       const std::string& session_id,
                                                       ReadingsContext* context) {
  auto config = store.Session(session_id);
  if (!config.ok()) return config.status();
  if (!config->has_value()) return Status::NotFound("no session '" + session_id + "' in the store");
  context->session_name = (*config)->name();
  context->variable = (*config)->variable();
  context->unit = (*config)->unit();
  auto agents = store.Agents(session_id);
  if (!agents.ok()) return agents.status();
  for (const msg::AgentState& a : *agents) {
    if (!a.display_name().empty()) context->person[a.agent_id()] = a.display_name();
  }
  auto rows = store.Readings(session_id);
  if (!rows.ok()) return rows.status();
  std::vector<msg::Measurement> readings;
  for (const store::ReadingRow& row : *rows) readings.push_back(row.reading);
  return readings;
}

}  // namespace

StatusOr<std::string> ReadingsCsv(store::SessionStore& store, const std::string& session_id) {
  ReadingsContext context;
  auto readings = StoredReadings(store, session_id, &context);
  if (!readings.ok()) return readings.status();
  return ReadingsCsv(*readings, context);
}

StatusOr<std::string> ReadingsGeoJson(store::SessionStore& store, const std::string& session_id) {
  ReadingsContext context;
  auto readings = StoredReadings(store, session_id, &context);
  if (!readings.ok()) return readings.status();
  return ReadingsGeoJson(*readings, context);
}

StatusOr<std::string> ReadingsGeoPackage(store::SessionStore& store,
                                         const std::string& session_id) {
  auto spec = SpecOf(store, session_id);
  if (!spec.ok()) return spec.status();
  ReadingsContext context;
  auto readings = StoredReadings(store, session_id, &context);
  if (!readings.ok()) return readings.status();
  return gis::ReadingsGeoPackage(*spec, *readings, context);
}

namespace {

// The session's spec and latest map, which must match its grid.
struct StoredMap {
  session::SessionSpec spec;
  msg::MapEstimate map;
  msg::SessionConfig config;
};

StatusOr<StoredMap> LatestStoredMap(store::SessionStore& store, const std::string& session_id) {
  auto config = store.Session(session_id);
  if (!config.ok()) return config.status();
  if (!config->has_value()) return Status::NotFound("no session '" + session_id + "' in the store");
  auto spec = session::SpecFromConfig(**config);
  if (!spec.ok()) return spec.status();
  auto map = store.LatestMap(session_id);
  if (!map.ok()) return map.status();
  if (!map->has_value()) return Status::NotFound("session '" + session_id + "' has no map yet");
  if ((*map)->estimate().size() != spec->grid.cells() ||
      (*map)->variance().size() != spec->grid.cells()) {
    return Status::DataLoss("the stored map does not match the session's grid");
  }
  return StoredMap{std::move(*spec), std::move(**map), std::move(**config)};
}

}  // namespace

StatusOr<NamedFile> LatestMapGeoTiff(store::SessionStore& store, const std::string& session_id,
                                     gis::TiffLayout layout) {
  auto stored = LatestStoredMap(store, session_id);
  if (!stored.ok()) return stored.status();
  const msg::SessionConfig& c = stored->config;
  auto tiff =
      gis::MapGeoTiff(stored->spec, stored->map, {c.name(), c.variable(), c.unit()}, layout);
  if (!tiff.ok()) return tiff.status();
  return NamedFile{ExportBaseName(c.name(), session_id, c.created_unix_ms()) + "_map.tif",
                   std::move(*tiff)};
}

StatusOr<std::vector<std::string>> WriteLatestMapRaster(store::SessionStore& store,
                                                        const std::string& session_id,
                                                        const std::string& base, MapFiles which) {
  auto stored = LatestStoredMap(store, session_id);
  if (!stored.ok()) return stored.status();
  const session::SessionSpec& spec = stored->spec;
  const msg::MapEstimate& m = stored->map;
  auto grids = gis::MapAsciiGrids(spec, m);
  if (!grids.ok()) return grids.status();
  std::vector<std::string> files;
  for (const auto& [name, bytes] : {std::pair{base + ".asc", &grids->estimate},
                                    {base + ".prj", &grids->prj},
                                    {base + "_variance.asc", &grids->variance},
                                    {base + "_variance.prj", &grids->prj}}) {
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically(name, *bytes));
    files.push_back(name);
  }
  if (which == MapFiles::kAsciiGrids) return files;
  const auto [lo, hi] = std::minmax_element(m.estimate().begin(), m.estimate().end());
  StatusOr<std::string> png = EncodeMapPng(m.estimate(), spec.grid.width, spec.grid.height, *lo,
                                           *hi, std::max(1, 400 / spec.grid.width));
  if (!png.ok()) return png.status();
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically(base + ".png", *png));
  files.push_back(base + ".png");
  std::ostringstream cells;
  cells << "x_m,y_m,lat_deg,lon_deg,estimate,variance\n";
  const LocalFrame frame = spec.frame();
  for (size_t g = 0; g < spec.grid.cells(); ++g) {
    const double x = spec.grid.CentreX(spec.grid.ColOf(g));
    const double y = spec.grid.CentreY(spec.grid.RowOf(g));
    const LatLon p = frame.ToWgs84(x, y);
    cells << Num(x) << ',' << Num(y) << ',' << Num(p.lat_deg) << ',' << Num(p.lon_deg) << ','
          << Num(m.estimate()[g]) << ',' << Num(m.variance()[g]) << '\n';
  }
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically(base + "_cells.csv", cells.str()));
  files.push_back(base + "_cells.csv");
  // What the rasters cannot say: which map, from how many readings, kriged how.
  const nlohmann::json about = {{"session_id", session_id},
                                {"version", m.version()},
                                {"measurement_count", m.measurement_count()},
                                {"provisional", m.provisional()},
                                {"variogram",
                                 {{"model", m.variogram().model()},
                                  {"nugget", m.variogram().nugget()},
                                  {"psill", m.variogram().psill()},
                                  {"range_m", m.variogram().range_m()}}},
                                {"neighbourhood_nmax", m.neighbourhood_nmax()},
                                {"kriging", geostat::KrigingMethodText(m.neighbourhood_nmax())}};
  BIONIC_RETURN_IF_ERROR(WriteFileAtomically(base + "_map.json", about.dump(2) + "\n"));
  files.push_back(base + "_map.json");
  return files;
}

}  // namespace bionic::store
