// The node loop: handlers get every sample (its own writers' told apart), periodic work runs on
// its period, a failed endpoint is reported (DDS domain 149), held operations of paced writers
// go out with no sample arriving (DDS domain 168), a node's own deadline starts a turn (DDS
// domain 171).
#include "dds/service_pump.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "support/dds_test_options.h"

namespace bionic::dds {
namespace {

constexpr int kDomain = 149;
constexpr int kDomainHeld = 168;
constexpr int kDomainTurnBy = 171;

TEST(ServicePump, HandlersGetEverySampleAndPeriodicWorkRuns) {
  auto node = Participant::Create(testing::TestDdsOptions(kDomain, "pump-node"));
  auto other = Participant::Create(testing::TestDdsOptions(kDomain, "pump-peer"));
  ASSERT_TRUE(node.ok() && other.ok());
  ServicePump pump(**node);
  std::vector<std::string> received, own_samples;
  int turns = 0, beats = 0;
  auto* reader = pump.On<msg::ServiceStatus>([&](Received<msg::ServiceStatus>& s) {
    if (!s.meta.valid_data) return;
    (pump.FromOwnWriter(s.meta) ? own_samples : received).push_back(s.data.service_id());
  });
  ASSERT_NE(reader, nullptr);
  auto* own = pump.MakeWriter<msg::ServiceStatus>();
  ASSERT_NE(own, nullptr);
  pump.EachTurn([&] { ++turns; });
  pump.Every(std::chrono::hours(1), [&] { ++beats; });  // the first turn runs it, then not
  ASSERT_TRUE(pump.status().ok());

  auto writer = (*other)->CreateWriter<msg::ServiceStatus>();
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->WaitForMatched(1, std::chrono::seconds(20)));
  ASSERT_TRUE(reader->WaitForMatched(2, std::chrono::seconds(20)));  // the peer's and its own
  msg::ServiceStatus self;
  self.service_id("self");
  ASSERT_TRUE(own->Write(self).ok());
  for (int i = 0; i < 5; ++i) {
    msg::ServiceStatus s;
    s.service_id("peer-" + std::to_string(i));
    ASSERT_TRUE((*writer)->Write(s).ok());
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  const Status run = pump.Run([&] {
    return (received.size() >= 5 && !own_samples.empty()) ||
           std::chrono::steady_clock::now() > deadline;
  });
  ASSERT_TRUE(run.ok()) << run.ToString();
  // Keep-last 1 per instance, each its own instance (the service id is the key): all five.
  std::sort(received.begin(), received.end());
  EXPECT_EQ(received, (std::vector<std::string>{"peer-0", "peer-1", "peer-2", "peer-3", "peer-4"}));
  // What its own writer wrote is told apart (a node skips its own maps and mirrors).
  EXPECT_EQ(own_samples, (std::vector<std::string>{"self"}));
  EXPECT_GE(turns, 1);
  EXPECT_EQ(beats, 1);
  pump.Due(0);
  int more = 0;
  ASSERT_TRUE(pump.Run([&] { return more++ == 1; }).ok());
  EXPECT_EQ(beats, 2);  // asked for early
}

// A map held back (its reader lost every fragment of the one before) goes out on a later turn
// of its own, once nothing waits for it: here the reader leaves and no sample arrives.
TEST(ServicePump, AHeldMapGoesOutWhenItsInstanceNoLongerWaits) {
  DdsOptions lossy = testing::TestDdsOptions(kDomainHeld, "pump-lossy");
  lossy.drop_fragments_percent = 100;
  auto node = Participant::Create(lossy);
  ASSERT_TRUE(node.ok()) << node.status().ToString();
  auto peer = Participant::Create(testing::TestDdsOptions(kDomainHeld, "pump-reader"));
  ASSERT_TRUE(peer.ok());
  auto reader = (*peer)->CreateReader<msg::MapEstimate>();
  ASSERT_TRUE(reader.ok());
  ServicePump pump(**node);
  auto* maps = pump.MakeWriter<msg::MapEstimate>();
  ASSERT_NE(maps, nullptr);
  ASSERT_TRUE(maps->WaitForMatched(1, Millis(10000)));
  msg::MapEstimate map;
  map.session_id("held");
  map.estimate().assign(20000, 0.5);  // fragmented, so never acknowledged
  for (uint64_t v = 1; v <= 2; ++v) {
    map.version(v);
    ASSERT_TRUE(maps->Write(map).ok());
  }
  ASSERT_EQ(maps->held(), 1u);
  int turns = 0;
  ASSERT_TRUE(pump.Run([&] { return ++turns > 3; }).ok());
  EXPECT_EQ(maps->held(), 1u);  // still waiting while the reader is there

  reader->reset();
  peer->reset();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  ASSERT_TRUE(
      pump.Run([&] { return maps->held() == 0 || std::chrono::steady_clock::now() > deadline; })
          .ok());
  EXPECT_EQ(maps->held(), 0u);
}

// A node's own deadline (a map it paces) starts the next turn by then, with no sample arriving
// and long before the idle wait would end.
TEST(ServicePump, TurnByStartsTheNextTurnByItsDeadline) {
  auto node = Participant::Create(testing::TestDdsOptions(kDomainTurnBy, "pump-turn-by"));
  ASSERT_TRUE(node.ok()) << node.status().ToString();
  ServicePump pump(**node);
  using Clock = std::chrono::steady_clock;
  std::vector<Clock::time_point> turns;
  pump.EachTurn([&] {
    turns.push_back(Clock::now());
    if (turns.size() == 1) pump.TurnBy(Clock::now() + std::chrono::milliseconds(50));
  });
  const Clock::time_point start = Clock::now();
  pump.TurnBy(start + std::chrono::milliseconds(20));
  // An idle wait of a minute: without the deadlines the two turns would take two.
  ASSERT_TRUE(pump.Run([&] { return turns.size() >= 2; }, std::chrono::minutes(1)).ok());
  ASSERT_EQ(turns.size(), 2u);
  EXPECT_LT(turns[1] - start, std::chrono::seconds(30));
}

}  // namespace
}  // namespace bionic::dds
