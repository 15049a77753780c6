// The session rules on their own: defaults and refusals of a creation request, the grid a
// session gets (fixed at its origin, or centred on the first agent), and a reading's own checks.
#include "gateway/session_rules.h"
#include "gateway/display_name.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geo.h"
#include "support/session_requests.h"

namespace bionic::gateway {
namespace {

api::CreateSessionRequest Centred(double cell_m, uint32_t width, uint32_t height) {
  api::CreateSessionRequest r;
  r.set_centre_on_first_agent(true);
  r.set_cell_size_m(cell_m);
  r.set_width_cells(width);
  r.set_height_cells(height);
  return r;
}

session::SessionSpec SpecOf(const StatusOr<msg::SessionConfig>& config) {
  EXPECT_TRUE(config.ok()) << config.status().ToString();
  auto spec = session::SpecFromConfig(*config);
  EXPECT_TRUE(spec.ok()) << spec.status().ToString();
  return *spec;
}

// On a concrete field: 40 × 30 cells of 5 m (200 m × 150 m) around a person at the Rutgers
// Newark campus. The person must stand at the grid's centre, 100 m east and 75 m north of the
// origin, with the origin south-west of them. With an even number of cells the centre is a cell
// corner: which of the four cells around it holds the person is left to rounding.
TEST(RegistrySessionRules, ACentredGridHasTheFirstAgentAtItsCentre) {
  auto checked = CheckSessionRequest(Centred(5, 40, 30), {});
  ASSERT_TRUE(checked.ok()) << checked.status().ToString();
  EXPECT_FALSE(checked->fixed_grid);
  const double lat = 40.7411, lon = -74.1751;
  const session::SessionSpec spec =
      SpecOf(MakeGridConfig("s-1", 1000, checked->request, lat, lon, /*centred=*/true));
  EXPECT_EQ(spec.grid.width, 40);
  EXPECT_EQ(spec.grid.height, 30);
  EXPECT_LT(spec.origin_lat_deg, lat);
  EXPECT_LT(spec.origin_lon_deg, lon);
  double x, y;
  spec.frame().ToLocal(lat, lon, &x, &y);
  EXPECT_NEAR(x, 100.0, 0.01);
  EXPECT_NEAR(y, 75.0, 0.01);
  int col, row;
  ASSERT_TRUE(spec.grid.CellOf(x, y, &col, &row));
  EXPECT_TRUE(col == 19 || col == 20) << col;
  EXPECT_TRUE(row == 14 || row == 15) << row;
  // The corners are as far from the person as the half-sides say.
  const LatLon ne = spec.frame().ToWgs84(200.0, 150.0);
  LocalFrame(lat, lon).ToLocal(ne.lat_deg, ne.lon_deg, &x, &y);
  EXPECT_NEAR(x, 100.0, 0.01);
  EXPECT_NEAR(y, 75.0, 0.01);
}

// An odd number of cells: the person is in the middle cell, at its centre.
TEST(RegistrySessionRules, AnOddCentredGridHasTheFirstAgentInItsMiddleCell) {
  auto checked = CheckSessionRequest(Centred(10, 11, 7), {});
  ASSERT_TRUE(checked.ok());
  const session::SessionSpec spec =
      SpecOf(MakeGridConfig("s-2", 1000, checked->request, -33.9, 18.4, /*centred=*/true));
  double x, y;
  spec.frame().ToLocal(-33.9, 18.4, &x, &y);
  int col, row;
  ASSERT_TRUE(spec.grid.CellOf(x, y, &col, &row));
  EXPECT_EQ(col, 5);
  EXPECT_EQ(row, 3);
  EXPECT_NEAR(x, spec.grid.CentreX(5), 0.01);
  EXPECT_NEAR(y, spec.grid.CentreY(3), 0.01);
}

TEST(RegistrySessionRules, AFixedGridStartsAtItsOrigin) {
  const api::CreateSessionRequest r = testing::GridRequest(10, 8);
  auto checked = CheckSessionRequest(r, {});
  ASSERT_TRUE(checked.ok());
  EXPECT_TRUE(checked->fixed_grid);
  const session::SessionSpec spec =
      SpecOf(MakeGridConfig("s-3", 1000, checked->request, 40.7643, -74.1712, false));
  EXPECT_DOUBLE_EQ(spec.origin_lat_deg, 40.7643);
  EXPECT_DOUBLE_EQ(spec.origin_lon_deg, -74.1712);
  EXPECT_EQ(spec.session_id, "s-3");
}

TEST(RegistrySessionRules, ARequestGetsItsDefaultsOrIsRefusedNamingTheField) {
  auto checked = CheckSessionRequest(Centred(2, 50, 40), {});
  ASSERT_TRUE(checked.ok());
  const api::CreateSessionRequest& r = checked->request;
  EXPECT_EQ(r.variable(), "vwc");
  EXPECT_EQ(r.unit(), "m3/m3");
  EXPECT_DOUBLE_EQ(r.value_max(), 0.7);
  EXPECT_EQ(r.strategy(), "sbs");
  EXPECT_EQ(r.variogram_model(), "spherical");
  EXPECT_DOUBLE_EQ(r.max_gps_accuracy_m(), 25.0);
  EXPECT_EQ(r.grid().width_cells(), 50u);
  EXPECT_EQ(r.grid().height_cells(), 40u);
  EXPECT_DOUBLE_EQ(r.grid().cell_size_m(), 2.0);

  const Status no_grid = CheckSessionRequest(api::CreateSessionRequest(), {}).status();
  EXPECT_EQ(no_grid.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(no_grid.message().find("centreOnFirstAgent"), std::string::npos);
  const Status big = CheckSessionRequest(Centred(2, 600, 600), {}).status();
  EXPECT_NE(big.message().find("at most 250000 cells"), std::string::npos) << big.message();
  EXPECT_TRUE(CheckSessionRequest(Centred(2, 600, 600), {400000}).ok());
  api::CreateSessionRequest outside = Centred(2, 10, 10);
  outside.add_obstacles()->set_col(10);
  EXPECT_NE(CheckSessionRequest(outside, {}).status().message().find("outside the grid"),
            std::string::npos);
  api::CreateSessionRequest bad_range = Centred(2, 10, 10);
  bad_range.set_value_min(0.5);
  bad_range.set_value_max(0.1);
  EXPECT_EQ(CheckSessionRequest(bad_range, {}).status().message(),
            "valueMin must be below valueMax");
}

TEST(RegistrySessionRules, AStartRuleIsCheckedAndReachesTheSession) {
  api::CreateSessionRequest ring = Centred(10, 15, 15);
  ring.set_start("ring:5");
  auto checked = CheckSessionRequest(ring, {});
  ASSERT_TRUE(checked.ok()) << checked.status().ToString();
  EXPECT_EQ(checked->request.start_team_size(), 4u);  // the paper's field team
  const session::SessionSpec spec =
      SpecOf(MakeGridConfig("s-1", 1000, checked->request, 40.7411, -74.1751, true));
  EXPECT_EQ(spec.start, "ring:5");
  EXPECT_EQ(spec.start_team_size, 4);
  ASSERT_TRUE(spec.StartSpots().has_value());
  EXPECT_EQ(spec.StartSpots()->ring_radius_cells, 5.0);
  // No rule and users' choice lay out no spots; a path, a typo or too many people are refused.
  for (const char* start : {"", "users"}) {
    api::CreateSessionRequest r = Centred(10, 15, 15);
    r.set_start(start);
    auto ok = CheckSessionRequest(r, {});
    ASSERT_TRUE(ok.ok()) << start;
    EXPECT_FALSE(SpecOf(MakeGridConfig("s-1", 1000, ok->request, 40.7411, -74.1751, true))
                     .StartSpots()
                     .has_value());
  }
  for (const char* start : {"file:/etc/passwd", "middle", "ring:0", "Ring"}) {
    api::CreateSessionRequest r = Centred(10, 15, 15);
    r.set_start(start);
    auto refused = CheckSessionRequest(r, {});
    ASSERT_FALSE(refused.ok()) << start;
    EXPECT_NE(refused.status().message().find("start"), std::string::npos);
  }
  ring.set_start_team_size(257);
  EXPECT_FALSE(CheckSessionRequest(ring, {}).ok());
}

TEST(RegistrySessionRules, NamesAreNfcTrimmedAndCompareWithoutCaseOrLookAlikes) {
  const auto name = [](const std::string& raw) {
    auto n = NormalizeDisplayName(raw, "displayName", 32);
    return n.ok() ? *n : "refused: " + n.status().message();
  };
  // NFC: "Zoë" typed with a combining diaeresis is the precomposed one.
  EXPECT_EQ(name("Zoe\xCC\x88"), "Zo\xC3\xAB");
  EXPECT_EQ(name("  Ana\xC2\xA0"), "Ana");  // a trailing no-break space is trimmed
  EXPECT_EQ(name("Jos\xC3\xA9 \xE6\x9D\x8E"), "Jos\xC3\xA9 \xE6\x9D\x8E");  // Latin with Han
  for (const char* refused : {"   ", "\xC2\xA0\xE3\x80\x80", "\xD0\x90na", "\xCE\x91lex"}) {
    EXPECT_EQ(name(refused).rfind("refused: ", 0), 0u) << refused;
  }
  EXPECT_EQ(NameKey(*NormalizeDisplayName("ANA", "n", 32)), NameKey("ana"));
  EXPECT_EQ(NameKey("Zo\xC3\xAB"), NameKey(*NormalizeDisplayName("zoe\xCC\x88", "n", 32)));
  EXPECT_NE(NameKey("Ana"), NameKey("Anna"));
  EXPECT_NE(NameKey("Ana B"), NameKey("AnaB"));
  // A name that only looks like another (here digit one and letter l) is the same name.
  EXPECT_EQ(NameKey("Pau1"), NameKey("Paul"));
}

TEST(RegistrySessionRules, AReadingIsCheckedOnItsOwnFields) {
  const int64_t now = 1'765'760'000'000;
  api::MeasurementRequest r;
  r.set_reading_id("r1");
  r.set_taken_unix_ms(now);
  r.mutable_fix()->set_lat_deg(40.7);
  r.mutable_fix()->set_lon_deg(-74.2);
  r.mutable_fix()->set_accuracy_m(30);
  r.set_value(0.2);
  EXPECT_TRUE(CheckReadingRequest(r, now, {}).ok());
  r.set_source("wifi");
  EXPECT_EQ(CheckReadingRequest(r, now, {}).message(), "source must be \"ble\" or \"manual\"");
  r.set_source("ble");
  r.set_value(std::nan(""));
  EXPECT_EQ(CheckReadingRequest(r, now, {}).message(), "value must be a finite number");
  r.set_value(0.2);
  EXPECT_FALSE(CheckReadingRequest(r, now + 11 * 60 * 1000 + 1, {1000, 1000}).ok());
  const Status coarse = CheckAccuracy(r.fix(), 25.0);
  EXPECT_EQ(coarse.code(), Status::Code::kOutOfRange);
  EXPECT_NE(coarse.message().find("30.0 m is worse than this session allows (25.0 m)"),
            std::string::npos);
  EXPECT_TRUE(CheckAccuracy(r.fix(), 30.0).ok());
}

TEST(RegistrySessionRules, ARejectedReadingIsExplainedToThePhone) {
  session::SessionSpec spec;
  spec.value_min = 0.0;
  spec.value_max = 0.7;
  EXPECT_TRUE(RejectionStatus(session::Rejection::kNone, spec, "m3/m3").ok());
  EXPECT_EQ(RejectionStatus(session::Rejection::kOutsideGrid, spec, "").message(),
            "the position is outside the session's field");
  EXPECT_EQ(RejectionStatus(session::Rejection::kInObstacle, spec, "").code(),
            Status::Code::kOutOfRange);
  EXPECT_EQ(RejectionStatus(session::Rejection::kOutOfRange, spec, "m3/m3").message(),
            "value must be between 0 and 0.7 m3/m3");
}

}  // namespace
}  // namespace bionic::gateway
