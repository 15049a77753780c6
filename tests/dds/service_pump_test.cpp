// The node loop: handlers get every sample (its own writers' told apart), periodic work runs on
// its period, a failed endpoint is reported; Settle and InstanceTracker, the bookkeeping nodes
// share (DDS domain 149).
#include "dds/service_pump.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "support/dds_test_options.h"

namespace bionic::dds {
namespace {

constexpr int kDomain = 149;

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

TEST(Settle, QuietAfterReadyOrTheMaximum) {
  Settle quiet(std::chrono::milliseconds(0), std::chrono::hours(1));
  EXPECT_FALSE(quiet.Done(/*ready=*/false));  // nothing matched yet: keep holding
  EXPECT_TRUE(quiet.Done(true));
  EXPECT_TRUE(quiet.Done(false));  // once done, done
  quiet.Restart();
  EXPECT_FALSE(quiet.Done(false));
  Settle bounded(std::chrono::hours(1), std::chrono::milliseconds(0));
  EXPECT_TRUE(bounded.Done(false));  // the maximum wins over a writer that never goes quiet
  Settle busy(std::chrono::hours(1), std::chrono::hours(1));
  busy.Touch();
  EXPECT_FALSE(busy.Done(true));
}

TEST(InstanceTracker, NamesANotificationsInstanceAndALostWritersKeys) {
  InstanceTracker<std::string> tracker;
  SampleMeta a, b, c;
  a.instance[0] = 1;
  a.writer_guid = "w1";
  b.instance[0] = 2;
  b.writer_guid = "w1";
  c.instance[0] = 3;
  c.writer_guid = "w2";
  tracker.Seen(a, "ana");
  tracker.Seen(b, "ben");
  tracker.Seen(c, "cem");
  SampleMeta gone;
  gone.instance[0] = 2;
  gone.valid_data = false;
  EXPECT_EQ(tracker.Of(gone), std::optional<std::string>("ben"));
  gone.instance[0] = 9;
  EXPECT_EQ(tracker.Of(gone), std::nullopt);
  EXPECT_EQ(tracker.TakeWriter("w1"), (std::set<std::string>{"ana", "ben"}));
  EXPECT_TRUE(tracker.TakeWriter("w1").empty());  // forgotten
  EXPECT_EQ(tracker.TakeWriter("w2"), (std::set<std::string>{"cem"}));
}

}  // namespace
}  // namespace bionic::dds
