#include "gis/readings_layer.h"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <ctime>
#include <memory>

#include "gis/gdal_support.h"
#include "gis/session_crs.h"

namespace bionic::gis {
namespace {

struct Column {
  const char* name;
  OGRFieldType type;
};

void SetReal(OGRFeature& f, const char* name, double v) {
  if (std::isfinite(v)) f.SetField(name, v);  // else the field stays NULL
}

void SetUtc(OGRFeature& f, const char* name, int64_t unix_ms) {
  const std::time_t seconds = static_cast<std::time_t>(unix_ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  const float second = static_cast<float>(utc.tm_sec) + static_cast<float>(unix_ms % 1000) / 1000;
  f.SetField(f.GetFieldIndex(name), utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday, utc.tm_hour,
             utc.tm_min, second, /*nTZFlag=*/100);  // 100: UTC
}

Status AddFeature(OGRLayer& layer, OGRCoordinateTransformation& to_crs, const msg::Measurement& m,
                  const ReadingsContext& context) {
  OGRFeature feature(layer.GetLayerDefn());
  double x = m.fix().lon_deg(), y = m.fix().lat_deg();
  if (std::isfinite(x) && std::isfinite(y) && to_crs.Transform(1, &x, &y)) {
    feature.SetGeometryDirectly(new OGRPoint(x, y));
  }
  feature.SetField("session_id", m.session_id().c_str());
  feature.SetField("measurement_id", m.measurement_id().c_str());
  feature.SetField("agent_id", m.agent_id().c_str());
  feature.SetField("agent_seq", static_cast<GIntBig>(m.agent_seq()));
  SetUtc(feature, "taken_utc", m.taken_unix_ms());
  SetReal(feature, "lat_deg", m.fix().lat_deg());
  SetReal(feature, "lon_deg", m.fix().lon_deg());
  SetReal(feature, "accuracy_m", m.fix().accuracy_m());
  SetReal(feature, "east_m", m.position().east_m());
  SetReal(feature, "north_m", m.position().north_m());
  feature.SetField("col", m.position().col());
  feature.SetField("row", m.position().row());
  SetReal(feature, "value", m.value());
  SetReal(feature, "vwc_m3m3", m.vwc_m3m3());
  SetReal(feature, "temperature_c", m.temperature_c());
  SetReal(feature, "ec_us_cm", m.ec_us_cm());
  feature.SetField("sensor_id", m.sensor_id().c_str());
  feature.SetField("source", m.source().c_str());
  feature.SetField("session_name", context.session_name.c_str());
  feature.SetField("person", context.PersonOf(m.agent_id()).c_str());
  feature.SetField("variable", context.variable.c_str());
  feature.SetField("unit", context.unit.c_str());
  if (layer.CreateFeature(&feature) != OGRERR_NONE) return GdalError("add a reading");
  return Status::Ok();
}

Status WriteLayer(GDALDataset& ds, const session::SessionSpec& spec,
                  const std::vector<msg::Measurement>& readings, const ReadingsContext& context) {
  OGRSpatialReference crs = SessionCrs(spec);  // CreateLayer takes it non-const
  CPLStringList options;
  options.SetNameValue("FID", "fid");
  options.SetNameValue("IDENTIFIER", (context.session_name + " readings").c_str());
  options.SetNameValue("DESCRIPTION", ("Readings of " + context.variable + " (" + context.unit +
                                       ") in the Bionic Swarm session " + spec.session_id)
                                          .c_str());
  OGRLayer* layer = ds.CreateLayer(kReadingsLayer, &crs, wkbPoint, options.List());
  if (layer == nullptr) return GdalError("make the readings layer");
  const Column columns[] = {
      {"session_id", OFTString},   {"measurement_id", OFTString}, {"agent_id", OFTString},
      {"agent_seq", OFTInteger64}, {"taken_utc", OFTDateTime},    {"lat_deg", OFTReal},
      {"lon_deg", OFTReal},        {"accuracy_m", OFTReal},       {"east_m", OFTReal},
      {"north_m", OFTReal},        {"col", OFTInteger},           {"row", OFTInteger},
      {"value", OFTReal},          {"vwc_m3m3", OFTReal},         {"temperature_c", OFTReal},
      {"ec_us_cm", OFTReal},       {"sensor_id", OFTString},      {"source", OFTString},
      {"session_name", OFTString}, {"person", OFTString},         {"variable", OFTString},
      {"unit", OFTString},
  };
  for (const Column& c : columns) {
    OGRFieldDefn field(c.name, c.type);
    if (layer->CreateField(&field) != OGRERR_NONE) return GdalError("add a column");
  }
  layer->SetMetadataItem("SESSION_ID", spec.session_id.c_str());
  layer->SetMetadataItem("SESSION_NAME", context.session_name.c_str());
  layer->SetMetadataItem("VARIABLE", context.variable.c_str());
  layer->SetMetadataItem("UNIT", context.unit.c_str());
  const OGRSpatialReference wgs84 = Wgs84();
  std::unique_ptr<OGRCoordinateTransformation> to_crs(
      OGRCreateCoordinateTransformation(&wgs84, &crs));
  if (!to_crs) return GdalError("transform WGS84 to the session's CRS");
  if (layer->StartTransaction() != OGRERR_NONE) return GdalError("start a transaction");
  for (const msg::Measurement& m : readings) {
    const Status added = AddFeature(*layer, *to_crs, m, context);
    if (!added.ok()) {
      layer->RollbackTransaction();
      return added;
    }
  }
  if (layer->CommitTransaction() != OGRERR_NONE) return GdalError("commit the readings");
  return Status::Ok();
}

}  // namespace

StatusOr<std::string> ReadingsGeoPackage(const session::SessionSpec& spec,
                                         const std::vector<msg::Measurement>& readings,
                                         const ReadingsContext& context) {
  RegisterGdalDrivers();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GPKG");
  if (driver == nullptr) return Status::Internal("GDAL has no GPKG driver");
  const std::string path = UniqueMemoryPath("readings", ".gpkg");
  GDALDataset* ds = driver->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  if (ds == nullptr) return GdalError("make a GeoPackage");
  const Status written = WriteLayer(*ds, spec, readings, context);
  GDALClose(ds);
  if (!written.ok()) {
    RemoveMemoryFiles(path);
    return written;
  }
  auto bytes = TakeMemoryFile(path);
  RemoveMemoryFiles(path);
  return bytes;
}

}  // namespace bionic::gis
