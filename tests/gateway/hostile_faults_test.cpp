// The gateway against disk faults: a journal that cannot be written is refused loudly and counts
// nothing, and a reading the recorder never confirmed is confirmed after a restart.
#include "hostile_support.h"

namespace bionic::gateway {
namespace {

using namespace hostile;  // NOLINT: the tests' own helpers

// --- Disk faults are loud and consistent --------------------------------------------------------

TEST(HostileClient, ANonWritableJournalIsRefusedLoudlyAndCountsNothing) {
  const fs::path dir = FreshDir("hostile_disk");
  GatewayUnderTest gateway(142, dir);
  ASSERT_GT(gateway.http_port(), 0);
  Api api(gateway.http_port());
  api.client.set_read_timeout(30, 0);
  auto created = api.Post(
      "/api/v1/sessions",
      {{"centreOnFirstAgent", true}, {"cellSizeM", 10}, {"widthCells", 15}, {"heightCells", 15}});
  ASSERT_EQ(created->status, 201);
  const std::string id = Body(created)["session"]["sessionId"], join = Body(created)["joinToken"];
  auto joined = api.Post("/api/v1/sessions/" + id + "/agents", {{"displayName", "Ana"}}, join);
  ASSERT_EQ(joined->status, 201);
  const std::string agent = Body(joined)["agentId"], token = Body(joined)["agentToken"];
  const std::string db_path = (dir / "gateway" / "gateway.sqlite").string();

  // Another writer holds the file (as a full disk would refuse the write): the first fix
  // cannot store the grid, so it is not defined.
  auto blocker = store::Database::Open(db_path);
  ASSERT_TRUE(blocker.ok());
  ASSERT_TRUE(blocker->Exec("BEGIN EXCLUSIVE").ok());
  const json state = {{"fix", Fix()}, {"stampUnixMs", std::to_string(NowUnixMs())}};
  const std::string state_path = "/api/v1/sessions/" + id + "/agents/" + agent + "/state";
  auto first_fix = api.Post(state_path, state, token);
  EXPECT_EQ(first_fix->status, 503) << first_fix->body;
  EXPECT_FALSE(Body(api.Get("/api/v1/sessions/" + id, join))["gridDefined"].get<bool>());
  ASSERT_TRUE(blocker->Exec("COMMIT").ok());
  ASSERT_EQ(api.Post(state_path, state, token)->status, 200);
  EXPECT_TRUE(Body(api.Get("/api/v1/sessions/" + id, join))["gridDefined"].get<bool>());

  // A reading that cannot be journaled: 503, /healthz says why, and it is not counted.
  ASSERT_TRUE(blocker->Exec("BEGIN EXCLUSIVE").ok());
  auto refused = api.Post("/api/v1/sessions/" + id + "/measurements", Reading("r-1", 0.3), token);
  EXPECT_EQ(refused->status, 503) << refused->body;
  EXPECT_NE(Body(api.Get("/healthz"))["problems"].dump().find("journal cannot be written"),
            std::string::npos);
  ASSERT_TRUE(blocker->Exec("COMMIT").ok());
  auto stored = api.Post("/api/v1/sessions/" + id + "/measurements", Reading("r-2", 0.3), token);
  ASSERT_EQ(stored->status, 201) << stored->body;
  EXPECT_EQ(Body(stored)["agentSeq"], 1);
  EXPECT_EQ(Body(api.Get("/healthz"))["problems"].dump().find("journal"), std::string::npos);

  // A journal folder that cannot be made: the error names the file.
  const fs::path not_a_dir = dir / "plain-file";
  std::ofstream(not_a_dir) << "x";
  auto opened = GatewayStore::Open((not_a_dir / "gateway.sqlite").string());
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(opened.status().message().find((not_a_dir / "gateway.sqlite").string()),
            std::string::npos)
      << opened.status().ToString();
}

// A reading whose confirmation from the recorder was lost (its write failed on a full disk, or
// the gateway died first) is republished at the restart, and the recorder's answer, though it
// had the reading already, confirms it: journalPending comes back to 0 and the store holds it
// once.
TEST(HostileClient, AnUnconfirmedReadingIsConfirmedAfterARestart) {
  const fs::path dir = FreshDir("hostile_pending");
  constexpr int kDomain = 147;
  std::atomic<bool> stop_recorder{false};
  auto participant = dds::Participant::Create(testing::TestDdsOptions(kDomain, "recorder-test"));
  ASSERT_TRUE(participant.ok());
  recorder::RecorderOptions recorder_options;
  recorder_options.store_path = (dir / "store.sqlite").string();
  std::thread recorder_thread([&] {
    const Status s = recorder::RunRecorderNode(**participant, recorder_options,
                                               [&] { return stop_recorder.load(); });
    EXPECT_TRUE(s.ok()) << s.ToString();
  });
  const auto pending_becomes = [](Api& api, int want) {
    for (const auto until = Clock::now() + std::chrono::seconds(30); Clock::now() < until;) {
      auto h = api.Get("/healthz");
      if (h && Body(h).value("journalPending", -1) == want) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  std::string id;
  {
    GatewayUnderTest gateway(kDomain, dir);
    ASSERT_GT(gateway.http_port(), 0);
    Api api(gateway.http_port());
    const Session s = CreateWithAgents(api, 1);
    id = s.id;
    for (const char* reading : {"r-1", "r-2"}) {
      auto posted = api.Post("/api/v1/sessions/" + s.id + "/measurements", Reading(reading, 0.3),
                             s.agents[0].second);
      ASSERT_EQ(posted->status, 201) << posted->body;
    }
    EXPECT_TRUE(pending_becomes(api, 0)) << "the recorder did not confirm both readings";
  }
  // The confirmation of r-2 is lost.
  {
    auto db = store::Database::Open((dir / "gateway" / "gateway.sqlite").string());
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->Exec("UPDATE journal SET acknowledged = 0 WHERE measurement_id = 'r-2'").ok());
  }
  {
    GatewayUnderTest again(kDomain, dir);
    Api api(again.http_port());
    EXPECT_TRUE(pending_becomes(api, 0))
        << "journalPending stayed at " << Body(api.Get("/healthz"))["journalPending"];
  }
  stop_recorder = true;
  recorder_thread.join();
  auto store = store::SessionStore::Open(recorder_options.store_path);
  ASSERT_TRUE(store.ok());
  auto rows = store->Readings(id);
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->size(), 2u);
}

}  // namespace
}  // namespace bionic::gateway
