#include "gateway/geotiff_export.h"

#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <vector>

#include "geostat/local_kriging.h"

namespace bionic::gateway {

StatusOr<std::string> MapGeoTiff(const session::SessionSpec& spec, const msg::MapEstimate& map,
                                 const GeoTiffInfo& info) {
  const int w = spec.grid.width, h = spec.grid.height;
  const size_t cells = spec.grid.cells();
  if (map.estimate().size() != cells || map.variance().size() != cells) {
    return Status::FailedPrecondition("the map does not match the session's grid");
  }
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (driver == nullptr) return Status::Internal("GDAL has no GTiff driver");
  static std::atomic<uint64_t> counter{0};
  const std::string path = "/vsimem/bionic-map-" + std::to_string(++counter) + ".tif";
  char** options = nullptr;
  options = CSLSetNameValue(options, "COMPRESS", "DEFLATE");
  options = CSLSetNameValue(options, "INTERLEAVE", "BAND");
  GDALDataset* ds = driver->Create(path.c_str(), w, h, 2, GDT_Float32, options);
  CSLDestroy(options);
  if (ds == nullptr) return Status::Internal(std::string("GDAL: ") + CPLGetLastErrorMsg());

  // North-up: the top-left corner is (0, height) metres in the local projection.
  double transform[6] = {0.0, spec.grid.cell_size_m, 0.0, h * spec.grid.cell_size_m,
                         0.0, -spec.grid.cell_size_m};
  ds->SetGeoTransform(transform);
  OGRSpatialReference srs;
  srs.SetWellKnownGeogCS("WGS84");
  srs.SetAE(spec.origin_lat_deg, spec.origin_lon_deg, 0.0, 0.0);
  srs.SetProjCS(("Bionic Swarm session " + spec.session_id).c_str());
  ds->SetSpatialRef(&srs);
  ds->SetMetadataItem("TIFFTAG_DOCUMENTNAME", info.title.c_str());
  ds->SetMetadataItem(
      "TIFFTAG_IMAGEDESCRIPTION",
      ("Kriged " + info.variable + " (" + info.unit + "), map version " +
       std::to_string(map.version()) + ", " + std::to_string(map.measurement_count()) +
       " readings, " + geostat::KrigingMethodText(map.neighbourhood_nmax()))
          .c_str());
  ds->SetMetadataItem("KRIGING", geostat::KrigingMethodText(map.neighbourhood_nmax()).c_str());
  ds->SetMetadataItem("NEIGHBOURHOOD_NMAX", std::to_string(map.neighbourhood_nmax()).c_str());
  ds->SetMetadataItem("SESSION_ID", spec.session_id.c_str());
  ds->SetMetadataItem("VARIABLE", info.variable.c_str());
  ds->SetMetadataItem("UNIT", info.unit.c_str());

  std::vector<float> estimate(cells), sd(cells);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const size_t g = spec.grid.Index(c, r);
      const size_t p = static_cast<size_t>(h - 1 - r) * w + c;  // image rows from the north
      const double e = map.estimate()[g], v = map.variance()[g];
      const bool blocked = spec.obstacles.Blocked(c, r);
      estimate[p] = blocked || !std::isfinite(e) ? kGeoTiffNoData : static_cast<float>(e);
      sd[p] = blocked || !std::isfinite(v) ? kGeoTiffNoData
                                           : static_cast<float>(std::sqrt(std::max(0.0, v)));
    }
  }
  CPLErr err = CE_None;
  int band_index = 1;
  for (auto [values, name] : {std::pair{&estimate, "estimate"}, {&sd, "standard deviation"}}) {
    GDALRasterBand* band = ds->GetRasterBand(band_index++);
    band->SetDescription((info.variable + " " + name).c_str());
    band->SetUnitType(info.unit.c_str());
    band->SetNoDataValue(kGeoTiffNoData);
    if (err == CE_None) {
      err = band->RasterIO(GF_Write, 0, 0, w, h, values->data(), w, h, GDT_Float32, 0, 0);
    }
  }
  GDALClose(ds);  // flushes into the memory file
  vsi_l_offset length = 0;
  GByte* bytes = VSIGetMemFileBuffer(path.c_str(), &length, TRUE);
  if (err != CE_None || bytes == nullptr) {
    if (bytes) CPLFree(bytes);
    VSIUnlink(path.c_str());
    return Status::Internal(std::string("GDAL could not write the GeoTIFF: ") +
                            CPLGetLastErrorMsg());
  }
  std::string out(reinterpret_cast<const char*>(bytes), static_cast<size_t>(length));
  CPLFree(bytes);
  return out;
}

}  // namespace bionic::gateway
