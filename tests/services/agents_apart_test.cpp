// People through the gateway's HTTP API, with the real kriging, planner and recorder processes
// behind it on a private DDS domain (131, 133):
// - three report fixes within 3 m of each other, then walk at the same time, each posting a
//   reading where it was sent. Every reading must be answered, no two people may hold the same
//   goal, and none may measure a cell another has measured (their first reading, where they
//   stand together, excepted);
// - four join a session whose start rule is a ring: each is sent to its own spot on the ring
//   before its first reading.
#include <gtest/gtest.h>

#include <barrier>
#include <chrono>
#include <cmath>
#include <set>

#include "support/gateway_under_test.h"
#include "support/services_under_test.h"

namespace bionic {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kDomain = 131;
constexpr double kLat = 40.7643, kLon = -74.1712;  // the first person: the grid's centre
constexpr int kPeople = 3;
constexpr int kReadings = 11;  // the first where they stand, then 10 where they are sent

struct Person {
  std::string agent, token;
  double lat = kLat, lon = kLon;
  std::vector<std::pair<int, int>> measured;  // cells of its readings, in order
  std::pair<int, int> goal{-1, -1};
};

json Post(httplib::Client& client, const std::string& path, const json& body,
          const std::string& token) {
  auto r = client.Post(path.c_str(), {{"Authorization", "Bearer " + token}}, body.dump(),
                       "application/json");
  EXPECT_TRUE(r) << path;
  if (!r) return json();
  EXPECT_LT(r->status, 300) << path << ": " << r->body;
  return json::parse(r->body, nullptr, false);
}

json Fix(const Person& p) { return testing::Fix(p.lat, p.lon, 3.0); }

// Polls the person's goal until it answers `reading_id` (or, with an empty id, until there is
// one); returns the goal, or null after the deadline.
json AwaitGoal(httplib::Client& client, const std::string& session, const Person& p,
               const std::string& reading_id, std::chrono::seconds deadline) {
  const auto until = Clock::now() + deadline;
  while (Clock::now() < until) {
    auto r = client.Get(("/api/v1/sessions/" + session + "/agents/" + p.agent + "/goal").c_str(),
                        {{"Authorization", "Bearer " + p.token}});
    if (r && r->status == 200) {
      json goal = json::parse(r->body, nullptr, false);
      if (reading_id.empty() || goal.value("forReadingId", "") == reading_id) return goal;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  return json();
}

// Whether the gateway hears kriging, planner and recorder on DDS within a minute.
bool Healthy(httplib::Client& admin) {
  const auto healthy_by = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < healthy_by) {
    auto h = admin.Get("/healthz");
    if (h && json::parse(h->body, nullptr, false).value("status", "") == "ok") return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

TEST(AgentsApart, ThreePeopleFromOneSpotAreAnsweredAndNeverSentToTheSameCell) {
  const fs::path dir = testing::FreshDir("agents_apart");
  testing::ServicesUnderTest services(kDomain, dir, "kriging-apart", {"--agent-timeout", "60"});
  testing::GatewayUnderTest gateway(kDomain, dir);
  ASSERT_GT(gateway.http_port(), 0);
  httplib::Client admin("127.0.0.1", gateway.http_port());
  admin.set_read_timeout(10, 0);
  // The services are heard on DDS before anyone walks.
  ASSERT_TRUE(Healthy(admin)) << "kriging, planner and recorder were not heard within 60 s";

  const json created = Post(admin, "/api/v1/sessions",
                            {{"name", "three at the laptop"},
                             {"centreOnFirstAgent", true},
                             {"cellSizeM", 10},
                             {"widthCells", 15},
                             {"heightCells", 15}},
                            "admin-secret");
  const std::string session = created["session"]["sessionId"];
  const std::string join = created["joinToken"];
  // Three people within 3 m: at the first one's spot, 2 m east of it and 2 m north of it.
  std::vector<Person> people(kPeople);
  const double m_per_deg_lat = 111320.0, m_per_deg_lon = 111320.0 * std::cos(kLat * M_PI / 180);
  people[1].lon += 2.0 / m_per_deg_lon;
  people[2].lat += 2.0 / m_per_deg_lat;
  for (int i = 0; i < kPeople; ++i) {
    const json joined = Post(admin, "/api/v1/sessions/" + session + "/agents",
                             {{"displayName", "person " + std::to_string(i)}}, join);
    people[i].agent = joined["agentId"];
    people[i].token = joined["agentToken"];
    Post(admin, "/api/v1/sessions/" + session + "/agents/" + people[i].agent + "/state",
         {{"fix", Fix(people[i])}, {"stampUnixMs", std::to_string(NowUnixMs())}}, people[i].token);
  }
  for (Person& p : people) {
    const json first = AwaitGoal(admin, session, p, "", std::chrono::seconds(15));
    ASSERT_FALSE(first.is_null()) << p.agent << " got no first goal";
  }

  // Every round, all three post at once (their readings reach the kriging service together),
  // then each waits for the answer to its own reading and walks to the waypoint.
  double slowest_answer_ms = 0.0;
  for (int k = 1; k <= kReadings; ++k) {
    std::barrier start(kPeople);
    std::vector<json> answers(kPeople);
    std::vector<double> waited_ms(kPeople, 0.0);
    std::vector<std::thread> walkers;
    for (int i = 0; i < kPeople; ++i) {
      walkers.emplace_back([&, i] {
        Person& p = people[i];
        httplib::Client client("127.0.0.1", gateway.http_port());
        client.set_read_timeout(10, 0);
        const std::string id = "r-" + std::to_string(k);
        start.arrive_and_wait();
        const json response = Post(client, "/api/v1/sessions/" + session + "/measurements",
                                   {{"readingId", id},
                                    {"takenUnixMs", std::to_string(NowUnixMs())},
                                    {"fix", Fix(p)},
                                    {"value", 0.2 + 0.01 * i + 0.002 * k},
                                    {"source", "manual"}},
                                   p.token);
        EXPECT_TRUE(response.value("accepted", false)) << response.dump();
        const auto posted = Clock::now();
        answers[i] = AwaitGoal(client, session, p, id, std::chrono::seconds(15));
        waited_ms[i] = std::chrono::duration<double, std::milli>(Clock::now() - posted).count();
      });
    }
    for (std::thread& t : walkers) t.join();
    std::set<std::pair<int, int>> goals;
    for (int i = 0; i < kPeople; ++i) {
      ASSERT_FALSE(answers[i].is_null())
          << people[i].agent << "'s reading " << k << " was never answered";
      slowest_answer_ms = std::max(slowest_answer_ms, waited_ms[i]);
      Person& p = people[i];
      // Where the reading was taken: the cell of the fix (the grid is centred on person 0).
      const double east = (p.lon - kLon) * m_per_deg_lon, north = (p.lat - kLat) * m_per_deg_lat;
      p.measured.push_back({static_cast<int>(std::floor((east + 75.0) / 10.0)),
                            static_cast<int>(std::floor((north + 75.0) / 10.0))});
      p.goal = {answers[i]["goal"].value("col", 0), answers[i]["goal"].value("row", 0)};
      goals.insert(p.goal);
      // Walk to the waypoint's centre.
      p.lat = answers[i]["waypointLatDeg"];
      p.lon = answers[i]["waypointLonDeg"];
    }
    EXPECT_EQ(goals.size(), static_cast<size_t>(kPeople)) << "two people share a goal, round " << k;
  }
  std::printf("slowest answer to a reading: %.0f ms\n", slowest_answer_ms);

  for (int i = 0; i < kPeople; ++i) {
    for (size_t r = 1; r < people[i].measured.size(); ++r) {
      for (int j = 0; j < kPeople; ++j) {
        if (j == i) continue;
        for (const auto& cell : people[j].measured) {
          EXPECT_NE(people[i].measured[r], cell)
              << "person " << i << "'s reading " << r + 1 << " is in a cell person " << j
              << " measured (" << cell.first << ", " << cell.second << ")";
        }
      }
    }
  }
}

TEST(AgentsApart, FourPeopleUnderARingGetDistinctSpotsOnItBeforeTheirFirstReading) {
  constexpr int kRingDomain = 133;
  const fs::path dir = testing::FreshDir("agents_ring");
  testing::ServicesUnderTest services(kRingDomain, dir, "kriging-apart", {"--agent-timeout", "60"});
  testing::GatewayUnderTest gateway(kRingDomain, dir);
  ASSERT_GT(gateway.http_port(), 0);
  httplib::Client admin("127.0.0.1", gateway.http_port());
  admin.set_read_timeout(10, 0);
  ASSERT_TRUE(Healthy(admin)) << "kriging, planner and recorder were not heard within 60 s";

  // 15 × 15 cells of 10 m centred on the first person; the ring: 5 cells around the centre.
  const json created = Post(admin, "/api/v1/sessions",
                            {{"name", "four on a ring"},
                             {"centreOnFirstAgent", true},
                             {"cellSizeM", 10},
                             {"widthCells", 15},
                             {"heightCells", 15},
                             {"start", "ring:5"}},
                            "admin-secret");
  const std::string session = created["session"]["sessionId"];
  EXPECT_EQ(created["session"].value("start", ""), "ring:5");
  EXPECT_EQ(created["session"].value("startTeamSize", 0), 4);
  const std::string join = created["joinToken"];
  std::vector<Person> people(4);
  std::set<std::pair<int, int>> spots;
  for (int i = 0; i < 4; ++i) {
    const json joined = Post(admin, "/api/v1/sessions/" + session + "/agents",
                             {{"displayName", "walker " + std::to_string(i)}}, join);
    people[i].agent = joined["agentId"];
    people[i].token = joined["agentToken"];
    // Everyone stands by the laptop, at the centre, and has taken no reading.
    Post(admin, "/api/v1/sessions/" + session + "/agents/" + people[i].agent + "/state",
         {{"fix", Fix(people[i])}, {"stampUnixMs", std::to_string(NowUnixMs())}}, people[i].token);
    const json first = AwaitGoal(admin, session, people[i], "", std::chrono::seconds(15));
    ASSERT_FALSE(first.is_null()) << people[i].agent << " got no first goal";
    EXPECT_TRUE(first.value("startSpot", false)) << first.dump();
    EXPECT_EQ(first.value("forReadingId", "x"), "");
    const int col = first["goal"].value("col", -1), row = first["goal"].value("row", -1);
    EXPECT_EQ(first["waypoint"].value("col", -2), col);
    EXPECT_EQ(first["waypoint"].value("row", -2), row);
    // On the ring: 5 cells from the centre cell (7, 7), at a quarter turn from the last.
    EXPECT_NEAR(std::hypot(col - 7.0, row - 7.0), 5.0, 0.75) << col << "," << row;
    spots.insert({col, row});
  }
  EXPECT_EQ(spots.size(), 4u) << "two people were sent to one start spot";
  EXPECT_EQ(spots, (std::set<std::pair<int, int>>{{12, 7}, {7, 12}, {2, 7}, {7, 2}}));
  // At the spot, the first reading is answered by the planner, no longer with a start spot.
  Person& p = people[0];
  const json goal = AwaitGoal(admin, session, p, "", std::chrono::seconds(1));
  p.lat = goal["waypointLatDeg"];
  p.lon = goal["waypointLonDeg"];
  const json response = Post(admin, "/api/v1/sessions/" + session + "/measurements",
                             {{"readingId", "first"},
                              {"takenUnixMs", std::to_string(NowUnixMs())},
                              {"fix", Fix(p)},
                              {"value", 0.3},
                              {"source", "manual"}},
                             p.token);
  EXPECT_TRUE(response.value("accepted", false)) << response.dump();
  const json next = AwaitGoal(admin, session, p, "first", std::chrono::seconds(15));
  ASSERT_FALSE(next.is_null()) << "the first reading was never answered";
  EXPECT_FALSE(next.value("startSpot", true));
}

}  // namespace
}  // namespace bionic
