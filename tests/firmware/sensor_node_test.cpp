#include "sensor_core/sensor_node.h"

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fake_phone_link.h"
#include "sim/manual_clock.h"
#include "sim/simulated_sensor.h"

namespace bionic::firmware {
namespace {

using nlohmann::json;
using testing::FakePhoneLink;

// A node wired to a simulated TEROS-12 with fixed values (2650 counts, 22.3 °C, 120 µS/cm).
class SensorNodeTest : public ::testing::Test {
 protected:
  SensorNodeTest() {
    sensor_options_.raw_counts = 2650.0;
    sensor_options_.temperature_c = 22.3;
    sensor_options_.ec_us_cm = 120.0;
  }

  void Build() {
    sensor_ = std::make_unique<SimulatedSensor>(sensor_options_, clock_);
    node_ = std::make_unique<SensorNode>(node_options_, clock_, *sensor_, link_);
  }

  // Ticks every millisecond, as the board's loop does, until the node is idle.
  void RunUntilIdle(uint32_t limit_ms = 30000) {
    for (uint32_t waited = 0; waited < limit_ms; ++waited) {
      node_->Tick();
      if (node_->Idle()) return;
      clock_.AdvanceMs(1);
    }
    FAIL() << "node not idle after " << limit_ms << " ms";
  }

  std::vector<json> Responses() const {
    std::vector<json> responses;
    for (const std::string& line : link_.Lines()) responses.push_back(json::parse(line));
    return responses;
  }

  ManualClock clock_{0};
  SimulatedSensorOptions sensor_options_;
  SensorNodeOptions node_options_;
  FakePhoneLink link_;
  std::unique_ptr<SimulatedSensor> sensor_;
  std::unique_ptr<SensorNode> node_;
};

TEST_F(SensorNodeTest, PingAnswersAtOnce) {
  Build();
  clock_.AdvanceMs(5000);
  link_.Write("PING p1\n");
  node_->Tick();
  EXPECT_TRUE(node_->Idle());
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["type"], "pong");
  EXPECT_EQ(responses[0]["id"], "p1");
  EXPECT_EQ(responses[0]["uptime_ms"], 5000);
}

TEST_F(SensorNodeTest, ReadReturnsTheConvertedReading) {
  Build();
  link_.Write("READ r1\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  const json& r = responses[0];
  EXPECT_EQ(r["ok"], true);
  EXPECT_EQ(r["type"], "reading");
  EXPECT_EQ(r["id"], "r1");
  EXPECT_EQ(r["seq"], 1);
  EXPECT_EQ(r["sensor_id"], "METER-TER12-T12-00000001");
  EXPECT_DOUBLE_EQ(r["vwc_m3m3"].get<double>(), 0.332);
  EXPECT_DOUBLE_EQ(r["temperature_c"].get<double>(), 22.3);
  EXPECT_EQ(r["ec_us_cm"], 120);
  EXPECT_EQ(r["status"], json::parse(R"({"vwc":"ok","temperature":"ok","ec":"ok"})"));
  EXPECT_EQ(r["crc"], true);
  EXPECT_EQ(r["retries"], 0);
  // aI! (~300 ms), aMC! and its service request (150 ms), aD0!: well under the announced 1 s.
  EXPECT_GT(r["duration_ms"].get<int>(), 400);
  EXPECT_LT(r["duration_ms"].get<int>(), 1000);
}

TEST_F(SensorNodeTest, ASoilPhProbeReportsItsOwnChannels) {
  sensor_options_.probe = SimulatedProbe::kSoilPh;
  sensor_options_.ph = 6.52;
  sensor_options_.temperature_c = 18.4;
  node_options_.profile.name = SoilPhProfile::kName;
  Build();
  link_.Write("INFO i\nREAD r\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 2u);
  EXPECT_EQ(responses[0]["sensor_id"], "BIONIC-PH01-PH-00000001");
  EXPECT_EQ(responses[0]["profile"], "soil-ph");
  EXPECT_EQ(responses[0]["channels"][0]["unit"], "pH");
  const json& r = responses[1];
  EXPECT_EQ(r["type"], "reading");
  EXPECT_EQ(r["channels"], json::parse(R"({"ph":6.52,"temperature":18.4})"));
  EXPECT_EQ(r["status"], json::parse(R"({"ph":"ok","temperature":"ok"})"));
  EXPECT_FALSE(r.contains("vwc_m3m3"));
  EXPECT_FALSE(r.contains("calibration"));
  EXPECT_EQ(r["crc"], true);
}

TEST_F(SensorNodeTest, AProbeOtherThanTheProfileSaysIsAnErrorNotAReading) {
  // A TEROS-12 announces 3 values; a board set up for the pH probe expects 2.
  node_options_.profile.name = SoilPhProfile::kName;
  Build();
  link_.Write("READ r\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["code"], "sensor_garbled");
  EXPECT_NE(responses[0]["message"].get<std::string>().find("3 values where 2 were expected"),
            std::string::npos);
}

TEST_F(SensorNodeTest, TheSecondReadReusesTheIdentification) {
  Build();
  link_.Write("READ a\n");
  RunUntilIdle();
  const uint32_t first = Responses()[0]["duration_ms"];
  link_.Write("READ b\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 2u);
  EXPECT_EQ(responses[1]["seq"], 2);
  EXPECT_LT(responses[1]["duration_ms"].get<uint32_t>(), first);  // no aI! this time
}

TEST_F(SensorNodeTest, InfoReportsTheIdentification) {
  sensor_options_.serial = "T12-00082937";
  Build();
  link_.Write("INFO\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["type"], "info");
  EXPECT_FALSE(responses[0].contains("id"));
  EXPECT_EQ(responses[0]["model"], "TER12");
  EXPECT_EQ(responses[0]["sensor_id"], "METER-TER12-T12-00082937");
}

TEST_F(SensorNodeTest, RequestsSplitAcrossWritesAreReassembled) {
  Build();
  for (const char* piece : {"RE", "AD", " r", "9", "\r", "\n"}) {
    link_.Write(piece);
    node_->Tick();
  }
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["id"], "r9");
  EXPECT_EQ(responses[0]["type"], "reading");
}

TEST_F(SensorNodeTest, PipelinedRequestsAreAnsweredInOrder) {
  Build();
  link_.Write("PING a\nREAD b\n\nPING c\nNOPE d\nINFO e\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 5u);  // the blank line gets no response
  EXPECT_EQ(responses[0]["id"], "a");
  EXPECT_EQ(responses[1]["id"], "b");
  EXPECT_EQ(responses[1]["type"], "reading");
  EXPECT_EQ(responses[2]["id"], "c");
  EXPECT_EQ(responses[2]["type"], "pong");
  EXPECT_EQ(responses[3]["id"], "d");
  EXPECT_EQ(responses[3]["code"], "unknown_command");
  EXPECT_EQ(responses[4]["id"], "e");
  EXPECT_EQ(responses[4]["type"], "info");
}

TEST_F(SensorNodeTest, RequestsBeyondTheQueueAreBusyAndAnsweredFirst) {
  node_options_.max_pending_requests = 4;
  Build();
  // READ 1 starts at once; 2 to 5 wait; 6 and 7 find the queue full.
  link_.Write("READ 1\nREAD 2\nREAD 3\nREAD 4\nREAD 5\nREAD 6\nPING 7\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 7u);
  EXPECT_EQ(responses[0]["id"], "6");
  EXPECT_EQ(responses[0]["code"], "busy");
  EXPECT_EQ(responses[0]["request"], "READ");
  EXPECT_EQ(responses[1]["id"], "7");
  EXPECT_EQ(responses[1]["code"], "busy");
  EXPECT_EQ(responses[1]["request"], "PING");
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(responses[2 + i]["id"], std::to_string(i + 1));
    EXPECT_EQ(responses[2 + i]["type"], "reading");
    EXPECT_EQ(responses[2 + i]["seq"], i + 1);
  }
}

TEST_F(SensorNodeTest, AnOverlongLineIsOneErrorAndTheNextRequestWorks) {
  Build();
  link_.Write(std::string(65, 'x') + "\nPING ok\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 2u);
  EXPECT_EQ(responses[0]["code"], "line_too_long");
  EXPECT_TRUE(responses[0]["request"].is_null());
  EXPECT_EQ(responses[1]["id"], "ok");
  // 64 bytes is still a request (an unknown one).
  link_.Write(std::string(64, 'x') + "\n");
  RunUntilIdle();
  EXPECT_EQ(Responses()[2]["code"], "unknown_command");
}

TEST_F(SensorNodeTest, AnAbsentSensorIsReportedAfterTheRetries) {
  sensor_options_.fault = SensorFault::kAbsent;
  Build();
  link_.Write("READ r1\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["ok"], false);
  EXPECT_EQ(responses[0]["id"], "r1");
  EXPECT_EQ(responses[0]["request"], "READ");
  EXPECT_EQ(responses[0]["code"], "sensor_absent");
  EXPECT_EQ(clock_.NowMs(), 3 * node_options_.sdi12.reply_timeout_ms);
}

TEST_F(SensorNodeTest, ASensorPluggedInLaterIsFound) {
  sensor_options_.fault = SensorFault::kAbsent;
  sensor_options_.fault_count = 3;  // the three attempts of the first READ
  Build();
  link_.Write("READ a\nREAD b\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 2u);
  EXPECT_EQ(responses[0]["code"], "sensor_absent");
  EXPECT_EQ(responses[1]["type"], "reading");
  EXPECT_EQ(responses[1]["seq"], 1);
}

TEST_F(SensorNodeTest, ATransientCrcFailureIsRetriedAndCounted) {
  sensor_options_.fault = SensorFault::kCrc;
  sensor_options_.fault_count = 1;
  Build();
  link_.Write("READ\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["type"], "reading");
  EXPECT_EQ(responses[0]["retries"], 1);
  EXPECT_DOUBLE_EQ(responses[0]["raw"]["counts"].get<double>(), 2650.0);
}

TEST_F(SensorNodeTest, PersistentFaultsMapToTheirErrorCodes) {
  const std::vector<std::pair<SensorFault, std::string>> cases = {
      {SensorFault::kCrc, "sensor_crc"},
      {SensorFault::kGarbled, "sensor_garbled"},
      {SensorFault::kTruncated, "sensor_garbled"},
      {SensorFault::kTimeout, "sensor_timeout"},
  };
  for (const auto& [fault, code] : cases) {
    link_ = FakePhoneLink();
    sensor_options_.fault = fault;
    Build();
    link_.Write("READ\n");
    RunUntilIdle();
    const auto responses = Responses();
    ASSERT_EQ(responses.size(), 1u) << SensorFaultName(fault);
    EXPECT_EQ(responses[0]["code"], code) << SensorFaultName(fault);
  }
}

TEST_F(SensorNodeTest, ErrorValuesGiveNullChannels) {
  sensor_options_.fault = SensorFault::kErrorValue;
  Build();
  link_.Write("READ\n");
  RunUntilIdle();
  const json r = Responses().at(0);
  EXPECT_EQ(r["ok"], true);
  EXPECT_TRUE(r["vwc_m3m3"].is_null());
  EXPECT_TRUE(r["temperature_c"].is_null());
  EXPECT_TRUE(r["ec_us_cm"].is_null());
  EXPECT_EQ(r["status"], json::parse(R"({"vwc":"sensor_error","temperature":"sensor_error",)"
                                     R"("ec":"sensor_error"})"));
  EXPECT_DOUBLE_EQ(r["raw"]["counts"].get<double>(), -9999.0);
}

TEST_F(SensorNodeTest, WithoutCrcTheDataIsNotChecked) {
  node_options_.sdi12.use_crc = false;
  sensor_options_.fault = SensorFault::kCrc;  // a flipped digit no one can detect
  Build();
  link_.Write("READ\n");
  RunUntilIdle();
  const json r = Responses().at(0);
  EXPECT_EQ(r["type"], "reading");
  EXPECT_EQ(r["crc"], false);
  EXPECT_EQ(r["retries"], 0);
}

TEST_F(SensorNodeTest, EveryNotificationFitsTheMtu) {
  link_.att_mtu = 23;
  Build();
  link_.Write("INFO i\nREAD r\nPING p\n");
  RunUntilIdle();
  for (const std::string& n : link_.notifications) EXPECT_LE(n.size(), 20u);
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 3u);
  EXPECT_EQ(responses[1]["type"], "reading");
}

TEST_F(SensorNodeTest, ARefusingStackDelaysButLosesNothing) {
  link_.refuse_every_other = true;
  link_.att_mtu = 23;
  Build();
  link_.Write("READ r\nPING p\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 2u);
  EXPECT_EQ(responses[0]["type"], "reading");
  EXPECT_EQ(responses[1]["type"], "pong");
}

TEST_F(SensorNodeTest, ADisconnectDropsThatPhonesRequestsAndResponses) {
  Build();
  link_.Write("READ old1\nPING old2\n");
  for (int i = 0; i < 50; ++i) {  // the READ is under way
    node_->Tick();
    clock_.AdvanceMs(1);
  }
  link_.connection_id = 0;
  node_->Tick();
  link_.connection_id = 2;  // another phone
  link_.Write("PING new\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0]["id"], "new");
  // The interrupted aI! (its 34-character reply takes ~290 ms) finished on the bus before the
  // new request ran, and no aMC! followed it.
  EXPECT_GT(responses[0]["uptime_ms"].get<int>(), 250);
  EXPECT_LT(responses[0]["uptime_ms"].get<int>(), 400);
}

TEST_F(SensorNodeTest, AReconnectBetweenTwoTicksIsANewSession) {
  Build();
  link_.Write("REA");
  node_->Tick();
  link_.connection_id = 7;  // disconnect and reconnect went unseen
  link_.Write("PING x\n");
  RunUntilIdle();
  const auto responses = Responses();
  ASSERT_EQ(responses.size(), 1u);  // "REAPING x" was not assembled
  EXPECT_EQ(responses[0]["type"], "pong");
}

TEST_F(SensorNodeTest, NothingIsReadWhileDisconnected) {
  link_.connection_id = 0;
  Build();
  link_.Write("PING\n");
  node_->Tick();
  EXPECT_TRUE(link_.notifications.empty());
  EXPECT_TRUE(node_->Idle());
}

TEST(SensorNodeOptions, ValidateChecksTheMembersAndTheQueues) {
  EXPECT_TRUE(SensorNodeOptions{}.Validate().ok());
  SensorNodeOptions options;
  options.sdi12.max_attempts = 0;
  EXPECT_NE(options.Validate().message().find("max_attempts"), std::string::npos);
  options = SensorNodeOptions{};
  options.max_queued_responses = options.max_pending_requests;
  EXPECT_NE(options.Validate().message().find("max_queued_responses"), std::string::npos);
  options = SensorNodeOptions{};
  options.profile.teros12.ec_min_us_cm = 1e6;
  EXPECT_NE(options.Validate().message().find("ec_min_us_cm"), std::string::npos);
  options = SensorNodeOptions{};
  options.profile.name = "lysimeter";
  EXPECT_NE(options.Validate().message().find("the profiles are teros12, soil-ph"),
            std::string::npos);
  options = SensorNodeOptions{};
  options.profile.name = "soil-ph";
  options.profile.soil_ph.ph_min = 14.0;
  EXPECT_NE(options.Validate().message().find("the range of 'ph'"), std::string::npos);
}

}  // namespace
}  // namespace bionic::firmware
