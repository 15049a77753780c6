#include "sensor_core/sdi12_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scripted_bus.h"
#include "sensor_core/sdi12_crc.h"
#include "sim/manual_clock.h"

namespace bionic::firmware {
namespace {

using testing::ScriptedBus;
using Commands = std::vector<std::string>;

std::string WithCrc(const std::string& reply) {
  const auto crc = EncodeSdi12Crc(Sdi12Crc16(reply));
  return reply + std::string(crc.data(), crc.size());
}

class Sdi12ReaderTest : public ::testing::Test {
 protected:
  // Polls every millisecond, as the board's loop does, until the outcome or `limit_ms`.
  bool RunUntilOutcome(Sdi12Reader& reader, uint32_t limit_ms = 20000) {
    for (uint32_t waited = 0; waited <= limit_ms; ++waited) {
      if (reader.Poll(&outcome_)) return true;
      clock_.AdvanceMs(1);
    }
    return false;
  }

  uint32_t SentAt(size_t index) const { return bus_.sent.at(index).at_ms - start_ms_; }
  uint32_t Elapsed() { return clock_.NowMs() - start_ms_; }

  uint32_t start_ms_ = 1000;
  ManualClock clock_{start_ms_};
  ScriptedBus bus_{clock_};
  Sdi12Options options_;
  Sdi12Outcome outcome_;
};

TEST_F(Sdi12ReaderTest, MeasuresWithCrcAndWaitsForTheServiceRequest) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") {
      bus_.ReplyIn(40, "00013\r\n");
      bus_.ReplyIn(400, "0\r\n");  // measurement done after 0.4 s of the announced 1 s
    }
    if (command == "0D0!") bus_.ReplyIn(300, WithCrc("0+2650.00+22.3+120") + "\r\n");
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));

  ASSERT_TRUE(outcome_.status.ok()) << outcome_.status.ToString();
  EXPECT_EQ(bus_.Commands(), (Commands{"0MC!", "0D0!"}));
  EXPECT_EQ(SentAt(0), 0u);
  EXPECT_EQ(SentAt(1), 400u);  // at the service request, not at 1 s
  EXPECT_EQ(outcome_.duration_ms, 700u);
  EXPECT_EQ(Elapsed(), 700u);
  ASSERT_EQ(outcome_.value_count, 3u);
  EXPECT_DOUBLE_EQ(outcome_.values[0].value, 2650.0);
  EXPECT_DOUBLE_EQ(outcome_.values[1].value, 22.3);
  EXPECT_DOUBLE_EQ(outcome_.values[2].value, 120.0);
  EXPECT_TRUE(outcome_.crc_checked);
  EXPECT_EQ(outcome_.retries, 0u);
  EXPECT_FALSE(reader.busy());
}

TEST_F(Sdi12ReaderTest, WithoutServiceRequestAsksAfterTheAnnouncedTimePlusMargin) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") bus_.ReplyIn(20, "00023\r\n");
    if (command == "0D0!") bus_.ReplyIn(30, WithCrc("0+2650.00+22.3+120") + "\r\n");
  };
  options_.ready_margin_ms = 100;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));

  ASSERT_TRUE(outcome_.status.ok()) << outcome_.status.ToString();
  ASSERT_EQ(bus_.sent.size(), 2u);
  EXPECT_EQ(SentAt(1), 20u + 2000u + 100u);
}

TEST_F(Sdi12ReaderTest, ZeroReadyTimeAsksForDataAtOnce) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0M!") bus_.ReplyIn(15, "00003\r\n");
    if (command == "0D0!") bus_.ReplyIn(15, "0+2650.00+22.3+120\r\n");
  };
  options_.use_crc = false;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  ASSERT_TRUE(outcome_.status.ok());
  EXPECT_EQ(bus_.Commands(), (Commands{"0M!", "0D0!"}));
  EXPECT_EQ(SentAt(1), 15u);
  EXPECT_FALSE(outcome_.crc_checked);
}

TEST_F(Sdi12ReaderTest, ASilentSensorIsAbsentAfterEveryAttemptTimedOut) {
  options_.reply_timeout_ms = 500;
  options_.max_attempts = 3;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kIdentify);
  ASSERT_TRUE(RunUntilOutcome(reader));

  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorAbsent);
  EXPECT_EQ(bus_.Commands(), (Commands{"0I!", "0I!", "0I!"}));
  EXPECT_EQ(SentAt(1), 500u);
  EXPECT_EQ(SentAt(2), 1000u);
  EXPECT_EQ(Elapsed(), 1500u);
  EXPECT_EQ(outcome_.retries, 2u);
  EXPECT_NE(outcome_.status.message().find("3 attempts"), std::string::npos);
}

TEST_F(Sdi12ReaderTest, NoReplyToTheDataCommandIsATimeout) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") bus_.ReplyIn(20, "00003\r\n");
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorTimeout);
  EXPECT_EQ(bus_.Commands(), (Commands{"0MC!", "0D0!", "0D0!", "0D0!"}));
}

TEST_F(Sdi12ReaderTest, RetriesTheDataCommandAfterACrcFailure) {
  int data_requests = 0;
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") bus_.ReplyIn(20, "00003\r\n");
    if (command == "0D0!") {
      std::string reply = WithCrc("0+2650.00+22.3+120");
      if (++data_requests == 1) reply[2] = '7';  // damaged on the first try only
      bus_.ReplyIn(30, reply + "\r\n");
    }
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  ASSERT_TRUE(outcome_.status.ok()) << outcome_.status.ToString();
  EXPECT_EQ(bus_.Commands(), (Commands{"0MC!", "0D0!", "0D0!"}));
  EXPECT_EQ(outcome_.retries, 1u);
  EXPECT_DOUBLE_EQ(outcome_.values[0].value, 2650.0);
  // The retry goes out as soon as the bad reply is complete, not after a timeout.
  EXPECT_EQ(SentAt(2), SentAt(1) + 30u);
}

TEST_F(Sdi12ReaderTest, PersistentCrcFailureEndsAsCrcError) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") bus_.ReplyIn(20, "00003\r\n");
    if (command == "0D0!") bus_.ReplyIn(30, "0+2650.00+22.3+120@@@\r\n");
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorCrc);
  EXPECT_EQ(outcome_.retries, 2u);
}

TEST_F(Sdi12ReaderTest, ATruncatedReplyIsGarbledAtTheTimeout) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0I!") bus_.ReplyIn(20, "013METER   TE");
  };
  options_.max_attempts = 1;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kIdentify);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorGarbled);
  EXPECT_EQ(Elapsed(), options_.reply_timeout_ms);
  EXPECT_NE(outcome_.status.message().find("013METER   TE"), std::string::npos);
}

TEST_F(Sdi12ReaderTest, AReplyWithoutCrBeforeLfIsGarbled) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0I!") bus_.ReplyIn(20, "013METER   TER12 201\n");
  };
  options_.max_attempts = 1;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kIdentify);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorGarbled);
}

TEST_F(Sdi12ReaderTest, ADamagedCharacterInsideAReplyMakesItGarbled) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") {
      bus_.ReplyIn(10, "000");
      bus_.DamagedIn(11);
      bus_.ReplyIn(12, "3\r\n");
    }
  };
  options_.max_attempts = 1;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorGarbled);
}

TEST_F(Sdi12ReaderTest, AcceptsACrcEndingInDel) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") bus_.ReplyIn(20, "00003\r\n");
    if (command == "0D0!") bus_.ReplyIn(30, WithCrc("0+1700.00-9991.0+250") + "\r\n");
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  ASSERT_TRUE(outcome_.status.ok()) << outcome_.status.ToString();
  EXPECT_EQ(outcome_.retries, 0u);
}

TEST_F(Sdi12ReaderTest, IgnoresNoiseBeforeAReplyAndStaleCharacters) {
  bus_.ReplyIn(0, "0\r\nleftover");  // buffered before the command: never read as its reply
  bus_.on_command = [&](const std::string& command) {
    if (command == "0I!") {
      bus_.DamagedIn(5);
      bus_.ReplyIn(5, std::string("\0", 1));
      bus_.ReplyIn(20, "013METER   TER12 201T12-00082937\r\n");
    }
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kIdentify);
  ASSERT_TRUE(RunUntilOutcome(reader));
  ASSERT_TRUE(outcome_.status.ok()) << outcome_.status.ToString();
  EXPECT_EQ(outcome_.identification.serial, "T12-00082937");
  EXPECT_EQ(outcome_.retries, 0u);
}

TEST_F(Sdi12ReaderTest, CollectsValuesOverSeveralDataCommands) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0M!") bus_.ReplyIn(20, "00003\r\n");
    if (command == "0D0!") bus_.ReplyIn(20, "0+2650.00+22.3\r\n");
    if (command == "0D1!") bus_.ReplyIn(20, "0+120\r\n");
  };
  options_.use_crc = false;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  ASSERT_TRUE(outcome_.status.ok()) << outcome_.status.ToString();
  EXPECT_EQ(bus_.Commands(), (Commands{"0M!", "0D0!", "0D1!"}));
  ASSERT_EQ(outcome_.value_count, 3u);
  EXPECT_DOUBLE_EQ(outcome_.values[2].value, 120.0);
}

TEST_F(Sdi12ReaderTest, MoreValuesThanAnnouncedAreGarbled) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0M!") bus_.ReplyIn(20, "00003\r\n");
    if (command == "0D0!") bus_.ReplyIn(20, "0+2650.00+22.3+120+5\r\n");
  };
  options_.use_crc = false;
  options_.max_attempts = 1;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorGarbled);
}

TEST_F(Sdi12ReaderTest, AnUnexpectedValueCountIsRetriedThenGarbled) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") bus_.ReplyIn(20, "00012\r\n");  // a TEROS-11 has no EC
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorGarbled);
  EXPECT_EQ(bus_.Commands(), (Commands{"0MC!", "0MC!", "0MC!"}));
  EXPECT_NE(outcome_.status.message().find("2 values where 3"), std::string::npos);
}

TEST_F(Sdi12ReaderTest, ALongerAnnouncedWaitThanAllowedIsGarbled) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0MC!") bus_.ReplyIn(20, "09993\r\n");
  };
  options_.max_attempts = 1;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kMeasure);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorGarbled);
  EXPECT_EQ(Elapsed(), 20u);
}

TEST_F(Sdi12ReaderTest, AnOverlongReplyIsGarbled) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0I!") bus_.ReplyIn(20, std::string(100, '0') + "\r\n");
  };
  options_.max_attempts = 1;
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kIdentify);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorGarbled);
}

TEST_F(Sdi12ReaderTest, TimingSurvivesTheClockWrapping) {
  start_ms_ = 0xFFFFFF00u;  // millis() wraps 256 ms into the job
  clock_ = ManualClock(start_ms_);
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kIdentify);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_EQ(outcome_.status.code(), ErrorCode::kSensorAbsent);
  EXPECT_EQ(SentAt(1), 500u);
  EXPECT_EQ(SentAt(2), 1000u);
  EXPECT_EQ(outcome_.duration_ms, 1500u);
}

TEST_F(Sdi12ReaderTest, ReportsEachOutcomeOnce) {
  bus_.on_command = [&](const std::string& command) {
    if (command == "0I!") bus_.ReplyIn(20, "013METER   TER12 201\r\n");
  };
  Sdi12Reader reader(options_, bus_, clock_);
  reader.Start(Sdi12Job::kIdentify);
  EXPECT_TRUE(reader.busy());
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_FALSE(reader.busy());
  EXPECT_FALSE(reader.Poll(&outcome_));
  // And the reader is reusable.
  reader.Start(Sdi12Job::kIdentify);
  ASSERT_TRUE(RunUntilOutcome(reader));
  EXPECT_TRUE(outcome_.status.ok());
}

TEST(Sdi12Options, ValidateNamesTheField) {
  EXPECT_TRUE(Sdi12Options{}.Validate().ok());
  Sdi12Options options;
  options.address = '?';
  EXPECT_NE(options.Validate().message().find("address"), std::string::npos);
  options = Sdi12Options{};
  options.max_attempts = 0;
  EXPECT_NE(options.Validate().message().find("max_attempts"), std::string::npos);
  options = Sdi12Options{};
  options.reply_timeout_ms = 0;
  EXPECT_NE(options.Validate().message().find("reply_timeout_ms"), std::string::npos);
}

}  // namespace
}  // namespace bionic::firmware
