// The GIS exports read back with GDAL and OGR: the GeoTIFF and COG (two bands, NoData at
// obstacles, the session's CRS), the ASCII grids (the same CRS through their .prj) and the
// readings' GeoPackage (points where the readings were taken, their columns and metadata).
// In memory only; the ogrinfo/gdalinfo check of the CLI's files is tests/cli/export_gis_test.sh.
#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <sstream>

#include "core/geo.h"
#include "gis/gdal_support.h"
#include "gis/map_raster.h"
#include "gis/readings_layer.h"
#include "gis/session_crs.h"

namespace bionic::gis {
namespace {

constexpr double kLat = 40.7636, kLon = -74.1721;

session::SessionSpec ThreeByTwo() {
  session::SessionSpec spec;
  spec.session_id = "s-1";
  spec.origin_lat_deg = kLat;
  spec.origin_lon_deg = kLon;
  spec.grid.width = 3;
  spec.grid.height = 2;
  spec.grid.cell_size_m = 10;
  spec.obstacles = fields::ObstacleMask::None(3, 2);
  spec.obstacles.blocked[spec.grid.Index(2, 1)] = 1;
  return spec;
}

msg::MapEstimate SixCells() {
  msg::MapEstimate map;
  map.estimate({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  map.variance({0.04, 0.04, 0.04, 0.01, 0.01, 0.01});
  map.neighbourhood_nmax(64);
  return map;
}

// BYTES as a memory file for as long as the object lives (with its sidecars).
class MemoryFile {
 public:
  MemoryFile(const std::string& path, std::string bytes) : path_(path), bytes_(std::move(bytes)) {
    VSIFCloseL(VSIFileFromMemBuffer(path_.c_str(), reinterpret_cast<GByte*>(bytes_.data()),
                                    bytes_.size(), FALSE));
  }
  ~MemoryFile() { VSIUnlink(path_.c_str()); }
  const char* path() const { return path_.c_str(); }

 private:
  std::string path_, bytes_;
};

GDALDatasetUniquePtr Open(const MemoryFile& file, unsigned flags) {
  RegisterGdalDrivers();
  return GDALDatasetUniquePtr(GDALDataset::Open(file.path(), flags));
}

TEST(GeoTiff, TwoBandsInTheLocalProjectionWithNoDataAtObstacles) {
  const session::SessionSpec spec = ThreeByTwo();
  auto tiff = MapGeoTiff(spec, SixCells(), {"Meadow", "vwc", "m3/m3"});
  ASSERT_TRUE(tiff.ok()) << tiff.status().ToString();
  MemoryFile file("/vsimem/geotiff_test.tif", *tiff);
  GDALDatasetUniquePtr ds = Open(file, GDAL_OF_RASTER);
  ASSERT_TRUE(ds);
  EXPECT_STREQ(ds->GetDriver()->GetDescription(), "GTiff");
  EXPECT_EQ(ds->GetRasterXSize(), 3);
  EXPECT_EQ(ds->GetRasterYSize(), 2);
  ASSERT_EQ(ds->GetRasterCount(), 2);
  double t[6];
  ASSERT_EQ(ds->GetGeoTransform(t), CE_None);
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[3], 20.0);  // north edge, metres
  EXPECT_DOUBLE_EQ(t[1], 10.0);
  EXPECT_DOUBLE_EQ(t[5], -10.0);
  ASSERT_NE(ds->GetSpatialRef(), nullptr);
  const OGRSpatialReference crs = SessionCrs(spec);
  EXPECT_TRUE(ds->GetSpatialRef()->IsSame(&crs));
  float top[3], bottom[3];
  GDALRasterBand* sd = ds->GetRasterBand(2);
  ASSERT_EQ(sd->RasterIO(GF_Read, 0, 0, 3, 1, top, 3, 1, GDT_Float32, 0, 0), CE_None);
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 1, 3, 1, bottom, 3, 1, GDT_Float32, 0, 0),
            CE_None);
  EXPECT_FLOAT_EQ(top[0], 0.1f);     // row 1 (north) first: variance 0.01 → sd 0.1
  EXPECT_FLOAT_EQ(top[2], kNoData);  // the obstacle
  EXPECT_FLOAT_EQ(bottom[0], 0.1f);  // estimate of cell (0, 0)
  EXPECT_STREQ(sd->GetDescription(), "vwc standard deviation");
  EXPECT_STREQ(sd->GetUnitType(), "m3/m3");
  EXPECT_EQ(sd->GetNoDataValue(), kNoData);
  // The file says how the map was kriged.
  EXPECT_STREQ(ds->GetMetadataItem("NEIGHBOURHOOD_NMAX"), "64");
  EXPECT_NE(std::string(ds->GetMetadataItem("KRIGING")).find("64 nearest"), std::string::npos);
}

TEST(GeoTiff, TheCloudOptimisedOneIsTiledWithTheSameBandsAndCrs) {
  const session::SessionSpec spec = ThreeByTwo();
  auto cog = MapGeoTiff(spec, SixCells(), {"Meadow", "vwc", "m3/m3"}, TiffLayout::kCloudOptimized);
  ASSERT_TRUE(cog.ok()) << cog.status().ToString();
  MemoryFile file("/vsimem/cog_test.tif", *cog);
  GDALDatasetUniquePtr ds = Open(file, GDAL_OF_RASTER);
  ASSERT_TRUE(ds);
  // GDAL marks the files its COG driver wrote, and says so when it opens them.
  EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
  EXPECT_STREQ(ds->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE"), "DEFLATE");
  ASSERT_EQ(ds->GetRasterCount(), 2);
  int block_x = 0, block_y = 0;
  ds->GetRasterBand(1)->GetBlockSize(&block_x, &block_y);
  EXPECT_EQ(block_x, 512);  // tiled, not stripped
  const OGRSpatialReference crs = SessionCrs(spec);
  EXPECT_TRUE(ds->GetSpatialRef()->IsSame(&crs));
  float top[3];
  ASSERT_EQ(ds->GetRasterBand(2)->RasterIO(GF_Read, 0, 0, 3, 1, top, 3, 1, GDT_Float32, 0, 0),
            CE_None);
  EXPECT_FLOAT_EQ(top[0], 0.1f);
  EXPECT_FLOAT_EQ(top[2], kNoData);
}

TEST(AsciiGrid, TheEstimateAndVarianceInTheGeoTiffsCrs) {
  const session::SessionSpec spec = ThreeByTwo();
  auto grids = MapAsciiGrids(spec, SixCells());
  ASSERT_TRUE(grids.ok()) << grids.status().ToString();
  EXPECT_EQ(grids->estimate.rfind("ncols        3\nnrows        2\n", 0), 0u) << grids->estimate;
  EXPECT_NE(grids->estimate.find("\n 0.4 0.5 -9999\n 0.1 0.2 0.3\n"), std::string::npos);
  EXPECT_NE(grids->variance.find("\n 0.01 0.01 -9999\n 0.04 0.04 0.04\n"), std::string::npos);
  EXPECT_NE(grids->prj.find("Azimuthal_Equidistant"), std::string::npos) << grids->prj;
  MemoryFile prj("/vsimem/ascii_test.prj", grids->prj);
  for (const auto& [text, north_row] :
       {std::pair{grids->estimate, std::vector<double>{0.4, 0.5, kNoData}},
        std::pair{grids->variance, std::vector<double>{0.01, 0.01, kNoData}}}) {
    MemoryFile file("/vsimem/ascii_test.asc", text);
    GDALDatasetUniquePtr ds = Open(file, GDAL_OF_RASTER);
    ASSERT_TRUE(ds);
    double t[6];
    ASSERT_EQ(ds->GetGeoTransform(t), CE_None);
    EXPECT_DOUBLE_EQ(t[0], 0.0);
    EXPECT_DOUBLE_EQ(t[3], 20.0);
    EXPECT_DOUBLE_EQ(t[1], 10.0);
    ASSERT_NE(ds->GetSpatialRef(), nullptr);
    const OGRSpatialReference crs = SessionCrs(spec);
    EXPECT_TRUE(ds->GetSpatialRef()->IsSame(&crs)) << grids->prj;
    double row[3];
    ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, 3, 1, row, 3, 1, GDT_Float64, 0, 0),
              CE_None);
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(row[c], north_row[c]) << c;  // read as Float32
  }
}

TEST(AsciiGrid, AMapOfAnotherGridIsRefused) {
  session::SessionSpec spec = ThreeByTwo();
  spec.grid.width = 4;
  EXPECT_EQ(MapAsciiGrids(spec, SixCells()).status().code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(MapGeoTiff(spec, SixCells(), {}).status().code(), Status::Code::kFailedPrecondition);
}

msg::Measurement ReadingAt(const session::SessionSpec& spec, double east_m, double north_m,
                           uint32_t seq) {
  const LatLon p = spec.frame().ToWgs84(east_m, north_m);
  msg::Measurement m;
  m.session_id(spec.session_id);
  m.measurement_id("m-" + std::to_string(seq));
  m.agent_id(seq % 2 ? "phone-a" : "phone-b");
  m.agent_seq(seq);
  m.taken_unix_ms(1766534400123LL + seq * 1000);  // a midnight UTC + 123 ms, then 1 s a reading
  m.fix().lat_deg(p.lat_deg);
  m.fix().lon_deg(p.lon_deg);
  m.fix().accuracy_m(3.5);
  m.position().east_m(east_m);
  m.position().north_m(north_m);
  m.value(0.1 * seq);
  m.vwc_m3m3(0.1 * seq);
  m.temperature_c(std::nan(""));
  m.ec_us_cm(120);
  m.source("phone");
  return m;
}

TEST(GeoPackage, ReadingsArePointsInTheMapsCrsWithTheirColumns) {
  const session::SessionSpec spec = ThreeByTwo();
  const std::vector<msg::Measurement> readings = {ReadingAt(spec, 5, 5, 1),
                                                  ReadingAt(spec, 25, 15, 2)};
  ReadingsContext context{"Meadow", "vwc", "m3/m3", {{"phone-a", "Ada"}}};
  auto gpkg = ReadingsGeoPackage(spec, readings, context);
  ASSERT_TRUE(gpkg.ok()) << gpkg.status().ToString();
  EXPECT_EQ(gpkg->substr(0, 16), std::string("SQLite format 3\0", 16));
  MemoryFile file("/vsimem/readings_test.gpkg", *gpkg);
  GDALDatasetUniquePtr ds = Open(file, GDAL_OF_VECTOR);
  ASSERT_TRUE(ds);
  EXPECT_STREQ(ds->GetDriver()->GetDescription(), "GPKG");
  OGRLayer* layer = ds->GetLayerByName(kReadingsLayer);
  ASSERT_NE(layer, nullptr);
  EXPECT_EQ(layer->GetFeatureCount(), 2);
  EXPECT_EQ(layer->GetGeomType(), wkbPoint);
  const OGRSpatialReference crs = SessionCrs(spec);
  ASSERT_NE(layer->GetSpatialRef(), nullptr);
  EXPECT_TRUE(layer->GetSpatialRef()->IsSame(&crs));
  EXPECT_STREQ(layer->GetMetadataItem("VARIABLE"), "vwc");
  EXPECT_STREQ(layer->GetMetadataItem("UNIT"), "m3/m3");
  OGRFeatureDefn* defn = layer->GetLayerDefn();
  const int value = defn->GetFieldIndex("value");
  ASSERT_GE(value, 0);
  EXPECT_EQ(defn->GetFieldDefn(value)->GetType(), OFTReal);
  EXPECT_EQ(defn->GetFieldDefn(defn->GetFieldIndex("taken_utc"))->GetType(), OFTDateTime);
  layer->ResetReading();
  OGRFeatureUniquePtr second;
  for (OGRFeatureUniquePtr f(layer->GetNextFeature()); f; f.reset(layer->GetNextFeature())) {
    if (std::string(f->GetFieldAsString("measurement_id")) == "m-2") second = std::move(f);
  }
  ASSERT_TRUE(second);
  const OGRPoint* point = second->GetGeometryRef()->toPoint();
  // Where the reading was taken, in the metres of the map (the projection and the local frame
  // agree to well under a millimetre).
  EXPECT_NEAR(point->getX(), 25.0, 1e-3);
  EXPECT_NEAR(point->getY(), 15.0, 1e-3);
  EXPECT_DOUBLE_EQ(second->GetFieldAsDouble("value"), 0.2);
  EXPECT_TRUE(second->IsFieldNull(defn->GetFieldIndex("temperature_c")));  // NaN: no channel
  EXPECT_STREQ(second->GetFieldAsString("person"), "");
  EXPECT_STREQ(second->GetFieldAsString("unit"), "m3/m3");
  int y, mo, d, h, mi, tz;
  float s;
  ASSERT_TRUE(
      second->GetFieldAsDateTime(defn->GetFieldIndex("taken_utc"), &y, &mo, &d, &h, &mi, &s, &tz));
  EXPECT_EQ(y, 2025);
  EXPECT_EQ(mo, 12);
  EXPECT_EQ(d, 24);
  EXPECT_EQ(mi, 0);
  EXPECT_NEAR(s, 2.123f, 1e-3);
  EXPECT_EQ(tz, 100);  // UTC
}

TEST(GeoPackage, NoReadingsIsAnEmptyLayer) {
  auto gpkg = ReadingsGeoPackage(ThreeByTwo(), {}, {});
  ASSERT_TRUE(gpkg.ok()) << gpkg.status().ToString();
  MemoryFile file("/vsimem/empty_test.gpkg", *gpkg);
  GDALDatasetUniquePtr ds = Open(file, GDAL_OF_VECTOR);
  ASSERT_TRUE(ds);
  ASSERT_NE(ds->GetLayerByName(kReadingsLayer), nullptr);
  EXPECT_EQ(ds->GetLayerByName(kReadingsLayer)->GetFeatureCount(), 0);
}

}  // namespace
}  // namespace bionic::gis
