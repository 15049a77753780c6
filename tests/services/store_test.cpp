// The session store and the exports made from it.
#include "store/session_store.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kriging/kriging_sessions.h"
#include "services/test_session.h"
#include "store/export.h"
#include "support/file_contents.h"

namespace bionic::store {
namespace {

namespace fs = std::filesystem;
using testing::TestReading;
using testing::TestSpec;

std::string TempStore(const std::string& name) {
  const fs::path path = fs::path(::testing::TempDir()) / (name + ".sqlite");
  fs::remove(path);
  fs::remove(path.string() + "-wal");
  fs::remove(path.string() + "-shm");
  return path.string();
}

using testing::Slurp;

TEST(SessionStore, StoresEachThingOnceAndReadsItBackExactly) {
  auto store = SessionStore::Open(TempStore("roundtrip"));
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  session::SessionSpec spec = TestSpec("s1");
  msg::SessionConfig v1 = session::ConfigFromSpec(spec);
  ASSERT_TRUE(*store->PutSession(v1));
  spec.revision = 2;
  spec.value_max = 0.5;
  ASSERT_TRUE(*store->PutSession(session::ConfigFromSpec(spec)));
  EXPECT_FALSE(*store->PutSession(v1));  // an older revision does not overwrite
  auto session = store->Session("s1");
  ASSERT_TRUE(session.ok() && session->has_value());
  EXPECT_EQ((*session)->revision(), 2u);
  EXPECT_EQ((*session)->value_max(), 0.5);

  const msg::Measurement a = TestReading(spec, "a", 1, 3, 4, 0.25);
  const msg::Measurement b = TestReading(spec, "b", 1, 7, 8, 0.35);
  EXPECT_TRUE(*store->PutReading(a, "writer-1", 1000));
  EXPECT_TRUE(*store->PutReading(b, "writer-2", 1001));
  EXPECT_FALSE(*store->PutReading(a, "writer-3", 2000));  // a replay: stored once
  auto readings = store->Readings("s1");
  ASSERT_TRUE(readings.ok());
  ASSERT_EQ(readings->size(), 2u);
  EXPECT_EQ((*readings)[0].reading.measurement_id(), "a-1");
  EXPECT_EQ((*readings)[0].reading.value(), 0.25);
  EXPECT_EQ((*readings)[0].reading.fix().lat_deg(), a.fix().lat_deg());
  EXPECT_EQ((*readings)[0].writer_guid, "writer-1");

  msg::GoalAssignment g;
  g.session_id("s1");
  g.agent_id("a");
  for (uint64_t seq : {1, 2, 3}) {
    g.seq(seq);
    g.waypoint().col(static_cast<int>(seq));
    EXPECT_TRUE(*store->PutGoal(g));
  }
  EXPECT_FALSE(*store->PutGoal(g));
  auto latest = store->LatestGoals("s1");
  ASSERT_TRUE(latest.ok());
  ASSERT_EQ(latest->size(), 1u);
  EXPECT_EQ((*latest)[0].seq(), 3u);
  EXPECT_EQ(store->Goals("s1")->size(), 3u);

  kriging::KrigingSessions k({});
  ASSERT_TRUE(k.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (uint32_t s = 1; s <= 4; ++s) k.OnMeasurement(TestReading(spec, "a", s, s, s, 0.1 * s), 0);
  const msg::MapEstimate map = k.Flush(0).front();
  EXPECT_TRUE(*store->PutMap(map));
  auto stored_map = store->LatestMap("s1");
  ASSERT_TRUE(stored_map.ok() && stored_map->has_value());
  EXPECT_EQ((*stored_map)->estimate(), map.estimate());
  EXPECT_EQ(store->MapVersions("s1")->size(), 1u);

  SampleRecord sample{"Measurement", "s1", "s1/a-1", "writer-1", 5, 6, "{}"};
  EXPECT_TRUE(*store->PutSample(sample));
  EXPECT_FALSE(*store->PutSample(sample));
  EXPECT_EQ(*store->SampleCount("Measurement"), 1);
}

TEST(Export, CsvGeoJsonAndRasterOfASession) {
  auto store = SessionStore::Open(TempStore("export"));
  ASSERT_TRUE(store.ok());
  const session::SessionSpec spec = TestSpec("field-1");
  ASSERT_TRUE(store->PutSession(session::ConfigFromSpec(spec)).ok());
  kriging::KrigingSessions k({});
  ASSERT_TRUE(k.OnConfig(session::ConfigFromSpec(spec), 0).ok());
  for (uint32_t s = 1; s <= 5; ++s) {
    const msg::Measurement m = TestReading(spec, "a", s, 2 * s, s, 0.05 * s);
    ASSERT_TRUE(store->PutReading(m, "w", 0).ok());
    k.OnMeasurement(m, 0);
  }
  ASSERT_TRUE(store->PutMap(k.Flush(0).front()).ok());

  auto csv = store::ReadingsCsv(*store, "field-1");
  ASSERT_TRUE(csv.ok());
  std::istringstream lines(*csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(
      header.rfind("session_id,measurement_id,agent_id,agent_seq,taken_utc,lat_deg,lon_deg", 0),
      0u);
  EXPECT_EQ(std::count(csv->begin(), csv->end(), '\n'), 6);

  auto geojson = store::ReadingsGeoJson(*store, "field-1");
  ASSERT_TRUE(geojson.ok());
  const nlohmann::json j = nlohmann::json::parse(*geojson);
  EXPECT_EQ(j["type"], "FeatureCollection");
  ASSERT_EQ(j["features"].size(), 5u);
  const nlohmann::json& f = j["features"][0];
  EXPECT_EQ(f["geometry"]["type"], "Point");
  // RFC 7946: longitude first.
  EXPECT_NEAR(f["geometry"]["coordinates"][0].get<double>(), spec.CellCentre(2, 1).lon_deg, 1e-12);
  EXPECT_NEAR(f["geometry"]["coordinates"][1].get<double>(), spec.CellCentre(2, 1).lat_deg, 1e-12);
  for (const auto& [key, value] : f["properties"].items()) {
    EXPECT_FALSE(value.is_object() || value.is_array()) << key;  // flat properties
  }
  EXPECT_FALSE(j.contains("crs"));

  const std::string base = (fs::path(::testing::TempDir()) / "field-1_map").string();
  auto files = store::WriteLatestMapRaster(*store, "field-1", base);
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  const std::string asc = Slurp(base + ".asc");
  EXPECT_EQ(asc.rfind("ncols        20\nnrows        20\n", 0), 0u) << asc.substr(0, 80);
  EXPECT_EQ(std::count(asc.begin(), asc.end(), '\n'), 6 + 20);
  EXPECT_NE(Slurp(base + ".prj").find("Azimuthal_Equidistant"), std::string::npos);
  EXPECT_EQ(Slurp(base + "_variance.prj"), Slurp(base + ".prj"));
  EXPECT_EQ(*files, (std::vector<std::string>{base + ".asc", base + ".prj", base + "_variance.asc",
                                              base + "_variance.prj", base + ".png",
                                              base + "_cells.csv", base + "_map.json"}));
  auto grids_only =
      store::WriteLatestMapRaster(*store, "field-1", base + "_only", store::MapFiles::kAsciiGrids);
  ASSERT_TRUE(grids_only.ok()) << grids_only.status().ToString();
  EXPECT_EQ(grids_only->size(), 4u);
  EXPECT_EQ(Slurp(base + "_only.asc"), asc);
  auto tiff = store::LatestMapGeoTiff(*store, "field-1", gis::TiffLayout::kCloudOptimized);
  ASSERT_TRUE(tiff.ok()) << tiff.status().ToString();
  EXPECT_EQ(tiff->bytes.substr(0, 2), "II");  // a little-endian TIFF
  EXPECT_EQ(tiff->name.substr(tiff->name.size() - 8), "_map.tif");
  auto gpkg = store::ReadingsGeoPackage(*store, "field-1");
  ASSERT_TRUE(gpkg.ok()) << gpkg.status().ToString();
  EXPECT_EQ(gpkg->rfind("SQLite format 3", 0), 0u);
  EXPECT_EQ(store::ReadingsGeoPackage(*store, "no-such-session").status().code(),
            Status::Code::kNotFound);
  EXPECT_EQ(store::LatestMapGeoTiff(*store, "no-such-session", gis::TiffLayout::kStripped)
                .status()
                .code(),
            Status::Code::kNotFound);
  EXPECT_EQ(Slurp(base + ".png").substr(1, 3), "PNG");
  const nlohmann::json about = nlohmann::json::parse(Slurp(base + "_map.json"));
  EXPECT_EQ(about["session_id"], "field-1");
  EXPECT_EQ(about["neighbourhood_nmax"], 0);
  EXPECT_EQ(about["kriging"], "global Ordinary Kriging (every reading)");
  EXPECT_GT(about["version"].get<int>(), 0);
  EXPECT_FALSE(store::ReadingsCsv(*store, "no-such-session").ok());
}

}  // namespace
}  // namespace bionic::store
