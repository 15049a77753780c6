// The bookkeeping every service node shares, without DDS: Settle holds work back until a burst
// has passed, InstanceTracker names what a notification without data was about, and
// SessionDisposed tells a session taken off DDS from a writer that went away.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <set>
#include <string>

#include "node/instance_tracker.h"
#include "node/settle.h"

namespace bionic::node {
namespace {

SampleMeta Meta(uint8_t instance, const std::string& writer) {
  SampleMeta meta;
  meta.instance[0] = instance;
  meta.writer_guid = writer;
  return meta;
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
  tracker.Seen(Meta(1, "w1"), "ana");
  tracker.Seen(Meta(2, "w1"), "ben");
  tracker.Seen(Meta(3, "w2"), "cem");
  SampleMeta gone = Meta(2, "");
  gone.valid_data = false;
  EXPECT_EQ(tracker.Of(gone), std::optional<std::string>("ben"));
  gone.instance[0] = 9;
  EXPECT_EQ(tracker.Of(gone), std::nullopt);
  EXPECT_EQ(tracker.TakeWriter("w1"), (std::set<std::string>{"ana", "ben"}));
  EXPECT_TRUE(tracker.TakeWriter("w1").empty());  // forgotten
  EXPECT_EQ(tracker.TakeWriter("w2"), (std::set<std::string>{"cem"}));
}

TEST(SessionDisposed, OnlyADisposalWithoutDataNamesTheSession) {
  InstanceTracker<std::string> seen;
  const SampleMeta config = Meta(4, "gateway");
  seen.Seen(config, "s-1");
  SampleMeta writer_gone = config;
  writer_gone.valid_data = false;
  writer_gone.instance_alive = false;
  EXPECT_EQ(SessionDisposed(seen, writer_gone), std::nullopt);
  SampleMeta disposed = writer_gone;
  disposed.disposed = true;
  EXPECT_EQ(SessionDisposed(seen, disposed), std::optional<std::string>("s-1"));
  EXPECT_EQ(SessionDisposed(seen, disposed), std::nullopt);  // forgotten once disposed
}

}  // namespace
}  // namespace bionic::node
