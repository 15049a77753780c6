// Paced topics under fragment loss (DDS domains 166, 167 and 170). A map larger than a UDP datagram
// travels in fragments; with some of them lost, a keep-last writer that replaces a map before a
// reader has all of it makes Fast DDS 2.9 abort that reader (DataReaderHistory.cpp:822,
// `vit != instances_.end()`). The paced writer (qos.h, IsPaced) never replaces a sample a
// reader lacks, so the reader lives and ends with the newest map.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "dds/participant.h"
#include "support/dds_test_options.h"

namespace bionic {
namespace {

using dds::Millis;
using testing::TestDdsOptions;

constexpr int kDomainLossy = 166;
constexpr int kDomainUnacknowledged = 167;
constexpr int kDomainWaiting = 170;

dds::DdsOptions Lossy(int domain, const std::string& name, int percent) {
  dds::DdsOptions options = TestDdsOptions(domain, name);
  options.drop_fragments_percent = percent;
  return options;
}

msg::MapEstimate Map(const std::string& session, uint64_t version, size_t cells) {
  msg::MapEstimate map;
  map.session_id(session);
  map.version(version);
  map.estimate().assign(cells, static_cast<double>(version));
  map.variance().assign(cells, 1.0);
  return map;
}

TEST(DdsOptionsFaults, DroppingFragmentsNeedsLocalhostAndAPercentage) {
  dds::DdsOptions options;
  std::string error;
  options.drop_fragments_percent = 30;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("localhost_only"), std::string::npos) << error;
  options.localhost_only = true;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.drop_fragments_percent = 101;
  EXPECT_FALSE(options.IsValid(&error));
}

// The probe's pattern, condensed: one session's 2 MB map replaced in quick succession while
// smaller maps of other sessions land between its versions (so the writer's history has
// holes, and its GAPs carry bitmaps), a third of the fragments lost. A keep-last writer
// aborts the reader within seconds; the paced one delivers the last version.
TEST(PacedWriter, AReaderOfFragmentedMapsOnALossyLinkLivesAndGetsTheNewest) {
  auto writer_side = dds::Participant::Create(Lossy(kDomainLossy, "paced-w", 30));
  ASSERT_TRUE(writer_side.ok()) << writer_side.status().ToString();
  auto reader_side = dds::Participant::Create(Lossy(kDomainLossy, "paced-r", 30));
  ASSERT_TRUE(reader_side.ok()) << reader_side.status().ToString();
  auto writer = (*writer_side)->CreateWriter<msg::MapEstimate>();
  ASSERT_TRUE(writer.ok());
  (*writer)->set_wait_before_holding(Millis(0));  // as in a service: hold, and Flush each round
  auto reader = (*reader_side)->CreateReader<msg::MapEstimate>();
  ASSERT_TRUE(reader.ok());
  ASSERT_TRUE((*writer)->WaitForMatched(1, Millis(10000)));
  ASSERT_TRUE((*reader)->WaitForMatched(1, Millis(10000)));

  constexpr uint64_t kRounds = 600;
  constexpr size_t kBigCells = 125000;  // 2 MB of doubles: about 32 fragments
  const std::map<std::string, uint64_t> kSmall{{"s0", 2}, {"s1", 3}, {"s2", 4}};  // every Nth
  std::map<std::string, uint64_t> newest;
  const auto take = [&] {
    for (auto& s : (*reader)->Take()) {
      if (!s.meta.valid_data) continue;
      uint64_t& seen = newest[s.data.session_id()];
      EXPECT_GT(s.data.version(), seen) << s.data.session_id() << " went back";
      seen = s.data.version();
      if (s.data.session_id() == "big") {
        EXPECT_EQ(s.data.estimate().size(), kBigCells);
      }
    }
  };
  for (uint64_t v = 1; v <= kRounds; ++v) {
    ASSERT_TRUE((*writer)->Write(Map("big", v, kBigCells)).ok());
    for (const auto& [session, every] : kSmall) {
      if (v % every == 0) {
        ASSERT_TRUE((*writer)->Write(Map(session, v, 100)).ok());
      }
    }
    (*writer)->Flush();
    take();
    // Paces the rounds like kriging's maps, a few milliseconds apart, not as a wait.
    std::this_thread::sleep_for(std::chrono::milliseconds(v % 5));
  }
  ASSERT_TRUE((*writer)->WaitForAcknowledgments(Millis(60000)).ok());
  EXPECT_EQ((*writer)->held(), 0u);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (newest["big"] != kRounds && std::chrono::steady_clock::now() < deadline) {
    (*reader)->WaitForData(Millis(200));
    take();
  }
  EXPECT_EQ(newest["big"], kRounds);
  EXPECT_EQ(newest["s0"], kRounds);  // 600 is even
  EXPECT_EQ(newest["s1"], kRounds);  // and a multiple of 3
  EXPECT_EQ(newest["s2"], kRounds);  // and of 4
}

// With every fragment lost the reader never acknowledges the big map. Its reliable stream
// from the writer then waits for that map, so it acknowledges nothing written after it either:
// each instance written twice holds its newest operation, one per instance however many
// writes came. Once the reader is gone nothing waits, and Flush hands the held ones over.
TEST(PacedWriter, AnUnacknowledgedInstanceHoldsOnlyItsNewestOperation) {
  auto writer_side = dds::Participant::Create(Lossy(kDomainUnacknowledged, "held-w", 100));
  ASSERT_TRUE(writer_side.ok()) << writer_side.status().ToString();
  auto writer = (*writer_side)->CreateWriter<msg::MapEstimate>();
  ASSERT_TRUE(writer.ok());
  (*writer)->set_wait_before_holding(Millis(0));
  {
    auto reader_side = dds::Participant::Create(TestDdsOptions(kDomainUnacknowledged, "held-r"));
    ASSERT_TRUE(reader_side.ok());
    auto reader = (*reader_side)->CreateReader<msg::MapEstimate>();
    ASSERT_TRUE(reader.ok());
    ASSERT_TRUE((*writer)->WaitForMatched(1, Millis(10000)));

    ASSERT_TRUE((*writer)->Write(Map("big", 1, 20000)).ok());  // 320 KB: fragmented
    EXPECT_EQ((*writer)->held(), 0u);
    for (uint64_t v = 2; v <= 5; ++v) ASSERT_TRUE((*writer)->Write(Map("big", v, 20000)).ok());
    EXPECT_EQ((*writer)->held(), 1u);
    ASSERT_TRUE((*writer)->Write(Map("small", 1, 10)).ok());  // a new instance goes out
    EXPECT_EQ((*writer)->held(), 1u);
    for (uint64_t v = 2; v <= 5; ++v) ASSERT_TRUE((*writer)->Write(Map("small", v, 10)).ok());
    EXPECT_EQ((*writer)->held(), 2u);
    EXPECT_EQ((*writer)->Flush(), 2u);
    EXPECT_EQ((*writer)->WaitForAcknowledgments(Millis(300)).code(),
              Status::Code::kDeadlineExceeded);
    EXPECT_EQ((*writer)->held(), 2u);
    EXPECT_FALSE((*reader)->WaitForData(Millis(300)));
  }
  // The reader's participant left: the writer unmatches it, and the held map goes out.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while ((*writer)->matched_readers() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ((*writer)->matched_readers(), 0);
  EXPECT_EQ((*writer)->Flush(), 0u);
  EXPECT_TRUE((*writer)->WaitForAcknowledgments(Millis(1000)).ok());
}

// A writer outside a loop that flushes first waits for its instance's acknowledgment (2 s by
// default), so that what a test, a replay or a bench writes goes out without a Flush; only
// then does it hold. Here the reader never acknowledges: every fragment is lost.
TEST(PacedWriter, AWriterOutsideALoopWaitsForTheAcknowledgmentBeforeItHolds) {
  auto writer_side = dds::Participant::Create(Lossy(kDomainWaiting, "wait-w", 100));
  ASSERT_TRUE(writer_side.ok());
  auto reader_side = dds::Participant::Create(TestDdsOptions(kDomainWaiting, "wait-r"));
  ASSERT_TRUE(reader_side.ok());
  auto writer = (*writer_side)->CreateWriter<msg::MapEstimate>();
  ASSERT_TRUE(writer.ok());
  auto reader = (*reader_side)->CreateReader<msg::MapEstimate>();
  ASSERT_TRUE(reader.ok());
  ASSERT_TRUE((*writer)->WaitForMatched(1, Millis(10000)));
  ASSERT_TRUE((*writer)->Write(Map("waits", 1, 20000)).ok());
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE((*writer)->Write(Map("waits", 2, 20000)).ok());
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(1900));
  EXPECT_EQ((*writer)->held(), 1u);
}

}  // namespace
}  // namespace bionic
