// A session planned from outside the project (DDS domain 160): the example planner of
// docs/extending.md, a C program on Cyclone DDS, plans a session whose strategy is "external"
// while the project's own services run beside it. A phone joins and measures through the
// gateway's HTTP API as for any session: each goal it gets is the example's (the nearest cell
// nobody measured), answers its reading, and the project's planner publishes nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <set>

#include "dds/participant.h"
#include "support/dds_test_options.h"
#include "support/system_test.h"

namespace bionic {
namespace {

using namespace system_test;  // NOLINT: the system tests' names

constexpr int kDomain = 160;
constexpr int kSide = 8;

struct Cell {
  int col, row;
  bool operator==(const Cell& o) const { return col == o.col && row == o.row; }
};

Cell CellOf(const json& c) { return {c.value("col", 0), c.value("row", 0)}; }

int Chebyshev(Cell a, Cell b) { return std::max(std::abs(a.col - b.col), std::abs(a.row - b.row)); }

// The example's rule: the nearest cell nobody measured (ties: lowest row, then column).
Cell NearestUnmeasured(Cell from, const std::set<std::pair<int, int>>& measured) {
  Cell best{-1, -1};
  int best_d = 1 << 20;
  for (int row = 0; row < kSide; ++row) {
    for (int col = 0; col < kSide; ++col) {
      if ((col == from.col && row == from.row) || measured.count({col, row})) continue;
      const int d = Chebyshev(from, {col, row});
      if (d < best_d) {
        best_d = d;
        best = {col, row};
      }
    }
  }
  return best;
}

TEST(ExternalPlanner, ACycloneDdsProgramPlansTheSessionAndPhonesSeeNoDifference) {
  const fs::path dir = testing::FreshDir("external_planner");
  ServicesUnderTest services(kDomain, dir, "kriging-external");
  Subprocess external({BIONIC_EXTERNAL_PLANNER, "--domain", std::to_string(kDomain), "--localhost"},
                      {}, (dir / "external-planner.log").string());
  ASSERT_TRUE(external.started());
  // Every goal on the wire, to see who wrote it.
  auto watcher = dds::Participant::Create(testing::TestDdsOptions(kDomain, "goal-watcher"));
  ASSERT_TRUE(watcher.ok());
  auto goals_on_wire = (*watcher)->CreateReader<msg::GoalAssignment>(dds::ReaderRole::kArchive);
  ASSERT_TRUE(goals_on_wire.ok());
  // The planner's, the recorder's mirror and the example's writers: matched before any goal, so
  // that none is missed (the example keeps only each person's newest for late joiners).
  ASSERT_TRUE((*goals_on_wire)->WaitForMatched(3, dds::Millis(60000)));

  testing::GatewayUnderTest gateway(kDomain, dir);
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  ASSERT_TRUE(Eventually([&] { return Body(api.Get("/healthz")).value("status", "") == "ok"; },
                         std::chrono::seconds(60)));
  auto strategies = Body(api.Get("/api/v1/strategies"));
  bool listed = false;
  for (const json& s : strategies["strategies"]) listed |= s.value("name", "") == "external";
  EXPECT_TRUE(listed) << strategies.dump();

  auto created = api.Post("/api/v1/sessions", {{"name", "planned elsewhere"},
                                               {"strategy", "external"},
                                               {"grid",
                                                {{"originLatDeg", 40.7643},
                                                 {"originLonDeg", -74.1712},
                                                 {"cellSizeM", 5},
                                                 {"widthCells", kSide},
                                                 {"heightCells", kSide}}}});
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string id = Body(created)["session"]["sessionId"];
  EXPECT_EQ(Body(created)["session"].value("strategy", ""), "external");
  auto joined = api.Post("/api/v1/sessions/" + id + "/agents", {{"displayName", "Ana"}});
  ASSERT_EQ(joined->status, 201) << joined->body;
  const std::string agent = Body(joined)["agentId"], token = Body(joined)["agentToken"];
  const std::string goal_path = "/api/v1/sessions/" + id + "/agents/" + agent + "/goal";

  // Standing in cell (2, 2), 12.5 m east and north of the origin.
  const double lat = 40.7643 + 12.5 / 111030.0, lon = -74.1712 + 12.5 / 84400.0;
  auto state = api.Post("/api/v1/sessions/" + id + "/agents/" + agent + "/state",
                        {{"fix", testing::Fix(lat, lon, 3.0)}}, token);
  ASSERT_EQ(state->status, 200) << state->body;
  ASSERT_EQ(CellOf(Body(state)["cell"]), (Cell{2, 2}));
  json goal;
  ASSERT_TRUE(Eventually(
      [&] {
        auto r = api.Get(goal_path, token);
        if (!r || r->status != 200) return false;
        goal = Body(r);
        return true;
      },
      std::chrono::seconds(60)))
      << "no first goal; the external planner's log is in " << dir;
  EXPECT_EQ(goal.value("strategy", ""), "external");
  EXPECT_EQ(goal.value("forReadingId", ""), "");
  EXPECT_EQ(CellOf(goal["goal"]), (Cell{1, 1}));

  // Each reading, taken where the last goal sent the phone, is answered by a goal naming it,
  // chosen by the example's rule from that cell; the gateway gave the cells their WGS84.
  std::set<std::pair<int, int>> measured;
  for (int k = 0; k < 6; ++k) {
    const Cell at = CellOf(goal["waypoint"]);
    ASSERT_NE(goal.value("waypointLatDeg", 0.0), 0.0);
    const std::string reading = "r" + std::to_string(k);
    auto posted = api.Post(
        "/api/v1/sessions/" + id + "/measurements",
        testing::Reading(reading, 0.2 + 0.01 * k,
                         testing::Fix(goal["waypointLatDeg"], goal["waypointLonDeg"], 3.0)),
        token);
    ASSERT_EQ(posted->status, 201) << posted->body;
    measured.insert({at.col, at.row});
    ASSERT_TRUE(Eventually(
        [&] {
          auto r = api.Get(goal_path, token);
          if (!r || r->status != 200) return false;
          goal = Body(r);
          return goal.value("forReadingId", "") == reading;
        },
        std::chrono::seconds(30)))
        << "reading " << reading << " was not answered";
    EXPECT_EQ(goal.value("strategy", ""), "external");
    const Cell expected = NearestUnmeasured(at, measured);
    EXPECT_EQ(CellOf(goal["goal"]), expected) << "after reading " << reading;
    EXPECT_LE(Chebyshev(CellOf(goal["waypoint"]), at), 1);
  }
  // The map is kriged as for any session.
  EXPECT_TRUE(Eventually(
      [&] {
        auto r = api.Get("/api/v1/sessions/" + id + "/map", token);
        return r && r->status == 200 && Body(r).value("measurementCount", 0) == 6;
      },
      std::chrono::seconds(60)));
  // Every goal on the wire is the example's (the recorder's mirror repeats them): its sequence
  // numbers are its clock's milliseconds, where the project's planner counts 1, 2, 3…
  std::set<uint64_t> seqs;
  for (const auto& g : (*goals_on_wire)->Take()) {
    if (!g.meta.valid_data || g.data.session_id() != id) continue;
    seqs.insert(g.data.seq());
    EXPECT_GT(g.data.seq(), 1000000000000u) << "a goal from another planner";
    EXPECT_EQ(g.data.strategy(), "external");
  }
  EXPECT_EQ(seqs.size(), 7u);
}

}  // namespace
}  // namespace bionic
