// Field shapes from GeoJSON and KML to grids and obstacle cells (through GDAL/OGR), and the
// progress figure.
#include "gateway/field_shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/geo.h"
#include "gateway/progress.h"

namespace bionic::gateway {
namespace {

constexpr double kLat = 40.7636, kLon = -74.1721;

std::string Ring(const std::vector<std::pair<double, double>>& metres) {
  const LocalFrame frame(kLat, kLon);
  std::string out = "[[";
  std::vector<std::pair<double, double>> closed = metres;
  closed.push_back(metres.front());
  for (size_t i = 0; i < closed.size(); ++i) {
    const LatLon p = frame.ToWgs84(closed[i].first, closed[i].second);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%s[%.10f,%.10f]", i ? "," : "", p.lon_deg, p.lat_deg);
    out += buffer;
  }
  return out + "]]";
}

std::string Feature(const std::string& role, const std::string& ring) {
  return R"({"type":"Feature","properties":{"role":")" + role +
         R"("},"geometry":{"type":"Polygon","coordinates":)" + ring + "}}";
}

std::string Collection(const std::vector<std::string>& features) {
  std::string out = R"({"type":"FeatureCollection","features":[)";
  for (size_t i = 0; i < features.size(); ++i) out += (i ? "," : "") + features[i];
  return out + "]}";
}

std::set<std::pair<int, int>> Cells(const FieldGrid& g) {
  std::set<std::pair<int, int>> out;
  for (const api::Cell& c : g.obstacles) out.insert({c.col(), c.row()});
  return out;
}

TEST(FieldShape, BoundaryAndNoGoAreaBecomeTheGridAndItsObstacles) {
  // 120 m × 100 m with the north-east corner cut off, a pond at 40–70 m east, 30–55 m north.
  const std::string doc =
      Collection({Feature("boundary", Ring({{0, 0}, {120, 0}, {120, 70}, {60, 100}, {0, 100}})),
                  Feature("nogo", Ring({{40, 30}, {70, 30}, {70, 55}, {40, 55}}))});
  auto grid = GridFromFieldShape(doc, 10.0);
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  EXPECT_EQ(grid->width, 12);
  EXPECT_EQ(grid->height, 10);
  EXPECT_NEAR(grid->origin_lat_deg, kLat, 1e-7);
  EXPECT_NEAR(grid->origin_lon_deg, kLon, 1e-7);
  EXPECT_EQ(grid->nogo_areas, 1);
  const auto blocked = Cells(*grid);
  for (int c = 4; c <= 6; ++c)
    for (int r = 3; r <= 5; ++r) EXPECT_TRUE(blocked.count({c, r})) << c << "," << r;
  // Touching the pond along an edge is not in it; the cut corner is outside.
  for (auto free :
       std::vector<std::pair<int, int>>{{3, 4}, {7, 4}, {5, 2}, {5, 6}, {5, 9}, {11, 6}, {0, 0}})
    EXPECT_FALSE(blocked.count(free)) << free.first << "," << free.second;
  EXPECT_TRUE(blocked.count({11, 9}));
  EXPECT_TRUE(blocked.count({10, 9}));
  // 9 pond cells plus the corner: cells whose centre lies north of the cut.
  int corner = 0;
  for (int c = 0; c < 12; ++c) {
    for (int r = 0; r < 10; ++r) {
      const double x = (c + 0.5) * 10, y = (r + 0.5) * 10;
      if (x > 60 && y > 70 + (120 - x) / 60 * 30) ++corner;
    }
  }
  EXPECT_EQ(blocked.size(), 9u + corner);
}

TEST(FieldShape, AFieldASliverOverWholeCellsGainsNoColumnOfObstacles) {
  // The trial's 121 m × 80 m field with 10 m cells: 12 × 8 cells, none of them obstacles (a
  // 13th column would be centred at 125 m, outside the field).
  const std::string doc =
      Collection({Feature("boundary", Ring({{0, 0}, {121, 0}, {121, 80}, {0, 80}}))});
  auto grid = GridFromFieldShape(doc, 10.0);
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  EXPECT_EQ(grid->width, 12);
  EXPECT_EQ(grid->height, 8);
  EXPECT_TRUE(grid->obstacles.empty()) << grid->obstacles.size() << " obstacle cells";
  // Past half a cell the centre is inside: 126 m makes 13 columns, all free.
  auto wider = GridFromFieldShape(
      Collection({Feature("boundary", Ring({{0, 0}, {126, 0}, {126, 80}, {0, 80}}))}), 10.0);
  ASSERT_TRUE(wider.ok());
  EXPECT_EQ(wider->width, 13);
  EXPECT_TRUE(wider->obstacles.empty());
}

TEST(FieldShape, ASinglePolygonWithoutRoleIsTheBoundaryAndKmlWorksToo) {
  const std::string one = Collection(
      {R"({"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":)" +
       Ring({{0, 0}, {50, 0}, {50, 30}, {0, 30}}) + "}}"});
  auto grid = GridFromFieldShape(one, 10.0);
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  EXPECT_EQ(grid->width, 5);
  EXPECT_EQ(grid->height, 3);
  EXPECT_TRUE(grid->obstacles.empty());

  const LocalFrame frame(kLat, kLon);
  std::string coords;
  for (auto [e, n] :
       std::vector<std::pair<double, double>>{{0, 0}, {40, 0}, {40, 40}, {0, 40}, {0, 0}}) {
    const LatLon p = frame.ToWgs84(e, n);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.10f,%.10f,0 ", p.lon_deg, p.lat_deg);
    coords += buffer;
  }
  const std::string kml =
      R"(<?xml version="1.0" encoding="UTF-8"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document>)"
      R"(<Placemark><name>boundary</name><Polygon><outerBoundaryIs><LinearRing><coordinates>)" +
      coords +
      R"(</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark></Document></kml>)";
  auto from_kml = GridFromFieldShape(kml, 10.0);
  ASSERT_TRUE(from_kml.ok()) << from_kml.status().ToString();
  EXPECT_EQ(from_kml->width, 4);
  EXPECT_EQ(from_kml->height, 4);
}

TEST(FieldShape, BadShapesAreRefusedWithTheReason) {
  const std::string square = Ring({{0, 0}, {50, 0}, {50, 50}, {0, 50}});
  auto none = GridFromFieldShape(Collection({}), 10.0);
  EXPECT_NE(none.status().message().find("exactly one polygon"), std::string::npos);
  auto two = GridFromFieldShape(
      Collection({Feature("boundary", square), Feature("boundary", square)}), 10.0);
  EXPECT_NE(two.status().message().find("found 2"), std::string::npos);
  auto garbage = GridFromFieldShape("{not json", 10.0);
  EXPECT_EQ(garbage.status().code(), Status::Code::kInvalidArgument);
  auto bowtie = GridFromFieldShape(
      Collection({Feature("boundary", Ring({{0, 0}, {50, 50}, {50, 0}, {0, 50}}))}), 10.0);
  EXPECT_NE(bowtie.status().message().find("crosses itself"), std::string::npos);
  auto huge = GridFromFieldShape(
      Collection({Feature("boundary", Ring({{0, 0}, {20000, 0}, {20000, 100}, {0, 100}}))}), 10.0);
  EXPECT_NE(huge.status().message().find("more than 1000 cells"), std::string::npos);
  auto covered =
      GridFromFieldShape(Collection({Feature("boundary", square), Feature("nogo", square)}), 10.0);
  EXPECT_NE(covered.status().message().find("no cell of the field is free"), std::string::npos);
}

TEST(FieldShape, ARequestWithAShapeGetsAFixedGrid) {
  api::CreateSessionRequest r;
  r.set_centre_on_first_agent(true);
  r.set_cell_size_m(10);
  r.set_field_geojson(Collection({Feature("boundary", Ring({{0, 0}, {50, 0}, {50, 30}, {0, 30}})),
                                  Feature("nogo", Ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}}))}));
  ASSERT_TRUE(ApplyFieldShape(&r).ok());
  EXPECT_FALSE(r.centre_on_first_agent());
  EXPECT_EQ(r.grid().width_cells(), 5u);
  EXPECT_EQ(r.grid().height_cells(), 3u);
  ASSERT_EQ(r.obstacles_size(), 1);
  EXPECT_EQ(r.obstacles(0).col(), 0);
  EXPECT_EQ(r.obstacles(0).row(), 0);
}

TEST(Progress, TheUnmappedShareOnlyFallsAsReadingsCoverTheField) {
  session::SessionSpec spec;
  spec.grid.width = 10;
  spec.grid.height = 10;
  spec.grid.cell_size_m = 10;
  spec.obstacles = fields::ObstacleMask::None(10, 10);
  std::vector<msg::Measurement> readings;
  EXPECT_DOUBLE_EQ(UnmappedShare(spec, readings, 20.0), 1.0);
  double last = 1.0;
  for (int i = 0; i < 30; ++i) {
    msg::Measurement m;
    m.position().east_m(5 + (i * 37) % 100);
    m.position().north_m(5 + (i * 53) % 100);
    readings.push_back(m);
    const double share = UnmappedShare(spec, readings, 20.0);
    EXPECT_LE(share, last);
    last = share;
  }
  // One reading at a cell centre covers the cells whose centres are within 20 m: 13 of them.
  msg::Measurement centre;
  centre.position().east_m(55);
  centre.position().north_m(55);
  EXPECT_NEAR(UnmappedShare(spec, {centre}, 20.0), 1.0 - 13.0 / 100.0, 1e-12);
  // Obstacles do not count.
  spec.obstacles.blocked[0] = 1;
  EXPECT_NEAR(UnmappedShare(spec, {centre}, 20.0), 1.0 - 13.0 / 99.0, 1e-12);
}

}  // namespace
}  // namespace bionic::gateway
