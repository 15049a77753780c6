#include "gis/map_raster.h"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal_priv.h>

#include <cmath>
#include <functional>
#include <vector>

#include "geostat/local_kriging.h"
#include "gis/gdal_support.h"
#include "gis/session_crs.h"

namespace bionic::gis {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

Status CheckGrid(const session::SessionSpec& spec, const msg::MapEstimate& map) {
  const size_t cells = spec.grid.cells();
  if (map.estimate().size() != cells || map.variance().size() != cells) {
    return Status::FailedPrecondition("the map does not match the session's grid");
  }
  return Status::Ok();
}

// One band per function of a cell's estimate and variance, north row first, NoData at
// obstacles and wherever the value is not finite.
using CellValue = std::function<double(double estimate, double variance)>;
struct Band {
  std::string description, unit;
  CellValue value;
};

StatusOr<Dataset> InMemory(const session::SessionSpec& spec, const msg::MapEstimate& map,
                           const std::vector<Band>& bands, GDALDataType type) {
  RegisterGdalDrivers();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (mem == nullptr) return Status::Internal("GDAL has no MEM driver");
  const int w = spec.grid.width, h = spec.grid.height;
  Dataset ds(mem->Create("", w, h, static_cast<int>(bands.size()), type, nullptr));
  if (!ds) return GdalError("make an in-memory raster");
  // North-up: the top-left corner is (0, height) metres in the local projection.
  double transform[6] = {0.0, spec.grid.cell_size_m, 0.0, h * spec.grid.cell_size_m,
                         0.0, -spec.grid.cell_size_m};
  ds->SetGeoTransform(transform);
  const OGRSpatialReference crs = SessionCrs(spec);
  ds->SetSpatialRef(&crs);
  std::vector<double> values(spec.grid.cells());
  for (size_t b = 0; b < bands.size(); ++b) {
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const size_t g = spec.grid.Index(c, r);
        const double v = bands[b].value(map.estimate()[g], map.variance()[g]);
        values[static_cast<size_t>(h - 1 - r) * w + c] =
            spec.obstacles.Blocked(c, r) || !std::isfinite(v) ? kNoData : v;
      }
    }
    GDALRasterBand* band = ds->GetRasterBand(static_cast<int>(b) + 1);
    band->SetDescription(bands[b].description.c_str());
    band->SetUnitType(bands[b].unit.c_str());
    band->SetNoDataValue(kNoData);
    if (band->RasterIO(GF_Write, 0, 0, w, h, values.data(), w, h, GDT_Float64, 0, 0) != CE_None) {
      return GdalError("fill a band");
    }
  }
  return ds;
}

// Writes SOURCE with DRIVER_NAME into memory and returns the file's bytes; with `prj`, also the
// .prj the driver writes beside it.
StatusOr<std::string> CopyToBytes(GDALDataset& source, const char* driver_name,
                                  const std::string& extension, const CPLStringList& options,
                                  std::string* prj = nullptr) {
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driver_name);
  if (driver == nullptr) return Status::Internal(std::string("GDAL has no ") + driver_name);
  const std::string path = UniqueMemoryPath("map", extension);
  GDALDataset* copy =
      driver->CreateCopy(path.c_str(), &source, FALSE, options.List(), nullptr, nullptr);
  if (copy == nullptr) {
    RemoveMemoryFiles(path);
    return GdalError(std::string("write the ") + driver_name + " file");
  }
  GDALClose(copy);  // flushes into the memory file
  auto bytes = TakeMemoryFile(path);
  StatusOr<std::string> sidecar = std::string();
  if (bytes.ok() && prj != nullptr) {
    sidecar = TakeMemoryFile(CPLResetExtension(path.c_str(), "prj"));
  }
  RemoveMemoryFiles(path);
  if (!sidecar.ok()) return sidecar.status();
  if (prj != nullptr && bytes.ok()) *prj = std::move(*sidecar);
  return bytes;
}

double Estimate(double estimate, double) { return estimate; }
double Variance(double, double variance) { return variance; }
double StandardDeviation(double, double variance) { return std::sqrt(std::max(0.0, variance)); }

}  // namespace

StatusOr<std::string> MapGeoTiff(const session::SessionSpec& spec, const msg::MapEstimate& map,
                                 const MapRasterInfo& info, TiffLayout layout) {
  BIONIC_RETURN_IF_ERROR(CheckGrid(spec, map));
  auto ds = InMemory(spec, map,
                     {{info.variable + " estimate", info.unit, Estimate},
                      {info.variable + " standard deviation", info.unit, StandardDeviation}},
                     GDT_Float32);
  if (!ds.ok()) return ds.status();
  GDALDataset& d = **ds;
  const std::string method = geostat::KrigingMethodText(map.neighbourhood_nmax());
  d.SetMetadataItem("TIFFTAG_DOCUMENTNAME", info.title.c_str());
  d.SetMetadataItem("TIFFTAG_IMAGEDESCRIPTION",
                    ("Kriged " + info.variable + " (" + info.unit + "), map version " +
                     std::to_string(map.version()) + ", " +
                     std::to_string(map.measurement_count()) + " readings, " + method)
                        .c_str());
  d.SetMetadataItem("KRIGING", method.c_str());
  d.SetMetadataItem("NEIGHBOURHOOD_NMAX", std::to_string(map.neighbourhood_nmax()).c_str());
  d.SetMetadataItem("SESSION_ID", spec.session_id.c_str());
  d.SetMetadataItem("VARIABLE", info.variable.c_str());
  d.SetMetadataItem("UNIT", info.unit.c_str());
  CPLStringList options;
  options.SetNameValue("COMPRESS", "DEFLATE");
  if (layout == TiffLayout::kStripped) options.SetNameValue("INTERLEAVE", "BAND");
  return CopyToBytes(d, layout == TiffLayout::kStripped ? "GTiff" : "COG", ".tif", options);
}

StatusOr<AsciiGrids> MapAsciiGrids(const session::SessionSpec& spec, const msg::MapEstimate& map) {
  BIONIC_RETURN_IF_ERROR(CheckGrid(spec, map));
  AsciiGrids grids;
  const std::pair<std::string*, CellValue> outputs[] = {{&grids.estimate, Estimate},
                                                        {&grids.variance, Variance}};
  CPLStringList options;
  options.SetNameValue("SIGNIFICANT_DIGITS", "10");
  for (const auto& [out, value] : outputs) {
    auto ds = InMemory(spec, map, {{"", "", value}}, GDT_Float64);
    if (!ds.ok()) return ds.status();
    auto asc = CopyToBytes(**ds, "AAIGrid", ".asc", options, &grids.prj);
    if (!asc.ok()) return asc.status();
    *out = std::move(*asc);
  }
  return grids;
}

}  // namespace bionic::gis
