// Reading admission on its own: duplicates by content, readings in flight, sequence numbers.
#include "gateway/reading_admission.h"

#include <gtest/gtest.h>

namespace bionic::gateway {
namespace {

namespace api = ::bionic::api::v1;

api::MeasurementRequest Reading(double value) {
  api::MeasurementRequest r;
  r.set_reading_id("r1");
  r.set_taken_unix_ms(1'765'760'000'000);
  r.mutable_fix()->set_lat_deg(40.76435);
  r.mutable_fix()->set_lon_deg(-74.17114);
  r.mutable_fix()->set_accuracy_m(3);
  r.set_value(value);
  return r;
}

TEST(RegistryReadingAdmission, AConflictingDuplicateIsRefusedAndTheSameContentIsIdempotent) {
  ReadingAdmission admission;
  const std::string hash = ReadingAdmission::ContentHash(Reading(0.21));
  auto first = admission.Check("a1:r1", "r1", hash);
  ASSERT_TRUE(first.ok());
  EXPECT_FALSE(first->has_value());  // new
  const uint32_t seq = admission.Reserve("a1:r1", "a1");
  EXPECT_EQ(seq, 1u);
  admission.Commit("a1:r1", "a1", hash, seq);
  // The same reading again (the phone did not hear the answer): the same number, stored once.
  for (int retry = 0; retry < 3; ++retry) {
    auto again = admission.Check("a1:r1", "r1", ReadingAdmission::ContentHash(Reading(0.21)));
    ASSERT_TRUE(again.ok());
    ASSERT_TRUE(again->has_value());
    EXPECT_EQ((*again)->agent_seq, 1u);
  }
  EXPECT_EQ(admission.journaled(), 1u);
  EXPECT_EQ(admission.readings_of("a1"), 1u);
  // The same id with another value is another reading under a used name: refused, clearly.
  const Status conflict =
      admission.Check("a1:r1", "r1", ReadingAdmission::ContentHash(Reading(0.35))).status();
  EXPECT_EQ(conflict.code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(conflict.message(), "readingId r1 was sent before with other content");
  // The same reading id from another agent is another reading.
  auto other = admission.Check("a2:r1", "r1", hash);
  ASSERT_TRUE(other.ok());
  EXPECT_FALSE(other->has_value());
}

TEST(RegistryReadingAdmission, EveryFieldButTheIdIsContent) {
  const api::MeasurementRequest base = Reading(0.21);
  const std::string hash = ReadingAdmission::ContentHash(base);
  api::MeasurementRequest renamed = base;
  renamed.set_reading_id("r2");
  EXPECT_EQ(ReadingAdmission::ContentHash(renamed), hash);
  api::MeasurementRequest r = base;
  r.mutable_fix()->set_accuracy_m(3.0000001);
  EXPECT_NE(ReadingAdmission::ContentHash(r), hash);
  r = base;
  r.mutable_sensor()->set_vwc_m3m3(0.0);  // given as 0 is not left out
  EXPECT_NE(ReadingAdmission::ContentHash(r), hash);
  r = base;
  r.set_source("manual");
  EXPECT_NE(ReadingAdmission::ContentHash(r), hash);
  r = base;
  r.set_taken_unix_ms(base.taken_unix_ms() + 1);
  EXPECT_NE(ReadingAdmission::ContentHash(r), hash);
}

TEST(RegistryReadingAdmission, AReadingBeingJournaledIsToldToWaitAndAFailedOneIsNotCounted) {
  ReadingAdmission admission;
  const std::string hash = ReadingAdmission::ContentHash(Reading(0.21));
  const uint32_t seq = admission.Reserve("a1:r1", "a1");
  EXPECT_EQ(admission.in_flight(), 1u);
  const Status busy = admission.Check("a1:r1", "r1", hash).status();
  EXPECT_EQ(busy.code(), Status::Code::kUnavailable);
  EXPECT_NE(busy.message().find("being stored at this moment"), std::string::npos);
  admission.Abort("a1:r1", "a1", seq);
  EXPECT_EQ(admission.in_flight(), 0u);
  EXPECT_EQ(admission.readings_of("a1"), 0u);
  auto retry = admission.Check("a1:r1", "r1", hash);
  ASSERT_TRUE(retry.ok());
  EXPECT_FALSE(retry->has_value());
  EXPECT_EQ(admission.Reserve("a1:r1", "a1"), seq);  // the number is handed out again
}

TEST(RegistryReadingAdmission, ReadingsInFlightAtOnceGetDistinctNumbersPerAgent) {
  ReadingAdmission admission;
  EXPECT_EQ(admission.Reserve("a1:r1", "a1"), 1u);
  EXPECT_EQ(admission.Reserve("a1:r2", "a1"), 2u);
  EXPECT_EQ(admission.Reserve("a2:r1", "a2"), 1u);  // each agent counts its own
  // The first fails while the second is still in flight: its number is not reused, so no two
  // readings of a1 ever share one.
  admission.Abort("a1:r1", "a1", 1);
  admission.Commit("a1:r2", "a1", "h2", 2);
  EXPECT_EQ(admission.Reserve("a1:r3", "a1"), 3u);
  EXPECT_EQ(admission.readings_of("a1"), 2u);
  EXPECT_EQ(admission.readings_of("a3"), 0u);
}

TEST(RegistryReadingAdmission, ARestoredJournalKnowsItsReadingsAndNumbers) {
  ReadingAdmission admission;
  admission.Restore("a1:r5", "a1", "h5", 5);
  admission.Restore("a1:r2", "a1", "h2", 2);
  EXPECT_EQ(admission.readings_of("a1"), 5u);
  EXPECT_EQ(admission.journaled(), 2u);
  auto again = admission.Check("a1:r2", "r2", "h2");
  ASSERT_TRUE(again.ok() && again->has_value());
  EXPECT_EQ((*again)->agent_seq, 2u);
  EXPECT_EQ(admission.Reserve("a1:r6", "a1"), 6u);
}

}  // namespace
}  // namespace bionic::gateway
