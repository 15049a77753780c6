#include "sim/simulated_sensor.h"

#include <gtest/gtest.h>

#include <string>

#include "sensor_core/sdi12_response.h"
#include "sim/manual_clock.h"

namespace bionic::firmware {
namespace {

// The simulated sensor is what the web app's tests will run against, so it must speak SDI-12
// as the real one does; these tests hold it to the firmware's own parsers.
class SimulatedSensorTest : public ::testing::Test {
 protected:
  // Sends `command`, waits `wait_ms` and returns what arrived.
  std::string Exchange(SimulatedSensor& sensor, const std::string& command,
                       uint32_t wait_ms = 600) {
    sensor.SendCommand(command);
    std::string received;
    for (uint32_t t = 0; t < wait_ms; ++t) {
      clock_.AdvanceMs(1);
      for (int c; (c = sensor.ReadByte()) >= 0;) received += static_cast<char>(c);
    }
    return received;
  }

  // A fresh sensor with options_: `measure` (0M! or 0MC!), then the data reply to 0D0!.
  std::string MeasureThenRead(const std::string& measure) {
    SimulatedSensor sensor(options_, clock_);
    Exchange(sensor, measure, 300);
    return Exchange(sensor, "0D0!");
  }

  static std::string WithoutCrLf(const std::string& reply) {
    EXPECT_GE(reply.size(), 2u);
    EXPECT_EQ(reply.substr(reply.size() - 2), "\r\n");
    return reply.substr(0, reply.size() - 2);
  }

  ManualClock clock_{0};
  SimulatedSensorOptions options_;
};

TEST_F(SimulatedSensorTest, IdentifiesAsATeros12) {
  SimulatedSensor sensor(options_, clock_);
  const std::string reply = Exchange(sensor, "0I!");
  EXPECT_EQ(reply, "013METER   TER12 412T12-00000001\r\n");
  EXPECT_TRUE(ParseIdentification(WithoutCrLf(reply), '0').ok());
}

TEST_F(SimulatedSensorTest, ThePhProbeIdentifiesAndMeasuresAsItself) {
  options_.probe = SimulatedProbe::kSoilPh;
  options_.ph = 6.52;
  options_.temperature_c = 18.4;
  SimulatedSensor sensor(options_, clock_);
  const std::string reply = Exchange(sensor, "0I!");
  EXPECT_EQ(reply, "014BIONIC  PH01  100PH-00000001\r\n");
  Result<Identification> id = ParseIdentification(WithoutCrLf(reply), '0');
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(id.value().vendor, "BIONIC");
  // Two values, ready in 1 s; the data after the service request.
  EXPECT_EQ(Exchange(sensor, "0MC!", 400), "00012\r\n0\r\n");
  const std::string data = WithoutCrLf(Exchange(sensor, "0D0!"));
  ASSERT_TRUE(ParseDataBlock(data, '0', true).ok());
  EXPECT_EQ(data.substr(0, data.size() - 3), "0+6.52+18.4");

  options_.fault = SensorFault::kErrorValue;
  SimulatedSensor failing(options_, clock_);
  Exchange(failing, "0M!", 400);
  EXPECT_EQ(WithoutCrLf(Exchange(failing, "0D0!")), "0-9999-9999");
}

TEST_F(SimulatedSensorTest, RepliesAtTwelveHundredBaud) {
  SimulatedSensor sensor(options_, clock_);
  sensor.SendCommand("0!");
  clock_.AdvanceMs(10 + 8);
  EXPECT_EQ(sensor.ReadByte(), -1);  // the first character needs 10 + 8.33 ms
  clock_.AdvanceMs(1);
  EXPECT_EQ(sensor.ReadByte(), '0');
  EXPECT_EQ(sensor.ReadByte(), -1);
}

TEST_F(SimulatedSensorTest, MeasuresWithCrcLikeTheSensor) {
  options_.raw_counts = 2650.0;
  options_.temperature_c = -3.2;
  options_.ec_us_cm = 120.0;
  SimulatedSensor sensor(options_, clock_);
  EXPECT_EQ(Exchange(sensor, "0MC!", 100), "00013\r\n");
  // The service request follows when the measurement completes (150 ms).
  std::string later;
  for (int t = 0; t < 200; ++t) {
    clock_.AdvanceMs(1);
    for (int c; (c = sensor.ReadByte()) >= 0;) later += static_cast<char>(c);
  }
  EXPECT_EQ(later, "0\r\n");
  const std::string data = WithoutCrLf(Exchange(sensor, "0D0!"));
  Result<DataBlock> block = ParseDataBlock(data, '0', true);
  ASSERT_TRUE(block.ok()) << block.status().ToString();
  EXPECT_EQ(data.substr(0, data.size() - 3), "0+2650.00-3.2+120");
  EXPECT_DOUBLE_EQ(block.value().values[1].value, -3.2);
  // Further data blocks are empty, with their CRC.
  EXPECT_TRUE(ParseDataBlock(WithoutCrLf(Exchange(sensor, "0D1!")), '0', true).ok());
}

TEST_F(SimulatedSensorTest, DataRequestedTooEarlyAbortsTheMeasurement) {
  SimulatedSensor sensor(options_, clock_);
  Exchange(sensor, "0M!", 50);
  EXPECT_EQ(Exchange(sensor, "0D0!"), "0\r\n");
}

TEST_F(SimulatedSensorTest, IgnoresOtherAddressesAndUnknownCommands) {
  SimulatedSensor sensor(options_, clock_);
  EXPECT_EQ(Exchange(sensor, "1I!"), "");
  EXPECT_EQ(Exchange(sensor, "0X!"), "");
  EXPECT_EQ(Exchange(sensor, "0I"), "");
  EXPECT_EQ(Exchange(sensor, "0!"), "0\r\n");
}

TEST_F(SimulatedSensorTest, TheSeedDeterminesTheValues) {
  auto measure = [&](uint64_t seed) {
    options_.seed = seed;
    return MeasureThenRead("0M!");
  };
  const std::string first = measure(7);
  EXPECT_EQ(measure(7), first);
  EXPECT_NE(measure(8), first);
  Result<DataBlock> block = ParseDataBlock(WithoutCrLf(first), '0', false);
  ASSERT_TRUE(block.ok());
  EXPECT_GE(block.value().values[0].value, 1900.0);
  EXPECT_LE(block.value().values[0].value, 3300.0);
}

TEST_F(SimulatedSensorTest, FaultsBreakTheRepliesAsDocumented) {
  auto data_reply = [&](SensorFault fault) {
    options_.fault = fault;
    return MeasureThenRead("0MC!");
  };
  std::string reply = data_reply(SensorFault::kGarbled);
  EXPECT_EQ(ParseDataBlock(WithoutCrLf(reply), '0', true).status().code(),
            ErrorCode::kSensorGarbled);
  reply = data_reply(SensorFault::kCrc);
  EXPECT_EQ(ParseDataBlock(WithoutCrLf(reply), '0', true).status().code(), ErrorCode::kSensorCrc);
  reply = data_reply(SensorFault::kTruncated);
  EXPECT_EQ(reply.find('\n'), std::string::npos);
  EXPECT_FALSE(reply.empty());
  EXPECT_EQ(data_reply(SensorFault::kTimeout), "");
  reply = data_reply(SensorFault::kErrorValue);
  EXPECT_EQ(reply.substr(0, 16), "0-9999-9999-9999");
}

TEST_F(SimulatedSensorTest, AFaultCountEndsTheFault) {
  options_.fault = SensorFault::kAbsent;
  options_.fault_count = 2;
  SimulatedSensor sensor(options_, clock_);
  EXPECT_EQ(Exchange(sensor, "0!"), "");
  EXPECT_EQ(Exchange(sensor, "0!"), "");
  EXPECT_EQ(Exchange(sensor, "0!"), "0\r\n");
}

TEST(SensorFaultNames, RoundTrip) {
  for (SensorFault fault :
       {SensorFault::kNone, SensorFault::kAbsent, SensorFault::kGarbled, SensorFault::kTruncated,
        SensorFault::kCrc, SensorFault::kTimeout, SensorFault::kErrorValue}) {
    EXPECT_EQ(ParseSensorFault(SensorFaultName(fault)), fault);
  }
  EXPECT_FALSE(ParseSensorFault("smoke").has_value());
}

}  // namespace
}  // namespace bionic::firmware
