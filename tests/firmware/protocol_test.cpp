#include "sensor_core/protocol.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "sensor_core/soil_ph.h"
#include "sensor_core/teros12.h"
#include "sensor_core/version.h"

namespace bionic::firmware {
namespace {

using nlohmann::json;

json ParseLine(const std::string& line) {
  EXPECT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
  EXPECT_LE(line.size(), kMaxResponseLineBytes);
  return json::parse(line);
}

const Teros12Profile kTeros12{Teros12Options{}};
const SoilPhProfile kSoilPh{SoilPhOptions{}};

ProfileReading TerosReading(Sdi12Value counts, Sdi12Value temperature, Sdi12Value ec) {
  const Sdi12Value values[] = {counts, temperature, ec};
  return kTeros12.Convert(values);
}

Identification TerosIdentification() {
  Identification id;
  id.sdi12_version = "1.3";
  id.vendor = "METER";
  id.model = "TER12";
  id.model_version = "201";
  id.serial = "T12-00082937";
  return id;
}

TEST(ParseRequest, ReadsTheThreeVerbsWithAndWithoutId) {
  ParsedRequest p = ParseRequest("READ");
  ASSERT_TRUE(p.status.ok());
  EXPECT_FALSE(p.blank);
  EXPECT_EQ(p.verb, Verb::kRead);
  EXPECT_EQ(p.id, "");

  p = ParseRequest("PING abc-1_Z");
  ASSERT_TRUE(p.status.ok());
  EXPECT_EQ(p.verb, Verb::kPing);
  EXPECT_EQ(p.id, "abc-1_Z");

  p = ParseRequest("INFO 0123456789abcdef");
  ASSERT_TRUE(p.status.ok());
  EXPECT_EQ(p.verb, Verb::kInfo);
  EXPECT_EQ(p.id, "0123456789abcdef");
}

TEST(ParseRequest, IgnoresCaseCrAndSurroundingBlanks) {
  for (const char* line : {"read r7", "  Read\tr7  ", "READ r7\r", "\tREAD  r7\r"}) {
    ParsedRequest p = ParseRequest(line);
    ASSERT_TRUE(p.status.ok()) << line;
    EXPECT_EQ(p.verb, Verb::kRead) << line;
    EXPECT_EQ(p.id, "r7") << line;
  }
}

TEST(ParseRequest, BlankLinesAreNoRequest) {
  for (const char* line : {"", "\r", "   ", " \t \r"}) {
    const ParsedRequest p = ParseRequest(line);
    EXPECT_TRUE(p.blank) << '"' << line << '"';
    EXPECT_TRUE(p.status.ok());
  }
}

TEST(ParseRequest, UnknownCommandsKeepAValidId) {
  ParsedRequest p = ParseRequest("MEASURE m1");
  EXPECT_EQ(p.status.code(), ErrorCode::kUnknownCommand);
  EXPECT_FALSE(p.verb.has_value());
  EXPECT_EQ(p.id, "m1");
  EXPECT_NE(p.status.message().find("MEASURE"), std::string::npos);
}

TEST(ParseRequest, RejectsBadIdsAndExtraTokens) {
  for (const char* line : {"READ r!1", "READ 0123456789abcdefg", "READ r\xc3\xa9"}) {
    const ParsedRequest p = ParseRequest(line);
    EXPECT_EQ(p.status.code(), ErrorCode::kBadRequest) << line;
    EXPECT_EQ(p.verb, Verb::kRead) << line;
    EXPECT_EQ(p.id, "") << line;
  }
  const ParsedRequest p = ParseRequest("READ r1 extra");
  EXPECT_EQ(p.status.code(), ErrorCode::kBadRequest);
  EXPECT_EQ(p.id, "r1");
}

TEST(FormatPong, CarriesVersionsAndUptime) {
  PongReport report;
  report.uptime_ms = 123456;
  const std::string line = FormatPong("p1", report);
  EXPECT_EQ(line, std::string(R"({"ok":true,"type":"pong","id":"p1","protocol":1,"firmware":")") +
                      kFirmwareVersion + R"(","uptime_ms":123456})" + "\n");
  const json j = ParseLine(FormatPong("", report));
  EXPECT_FALSE(j.contains("id"));
}

TEST(FormatInfo, SplitsTheIdentification) {
  const json j = ParseLine(FormatInfo("i1", '0', TerosIdentification(), kTeros12));
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["type"], "info");
  EXPECT_EQ(j["id"], "i1");
  EXPECT_EQ(j["address"], "0");
  EXPECT_EQ(j["sdi12_version"], "1.3");
  EXPECT_EQ(j["vendor"], "METER");
  EXPECT_EQ(j["model"], "TER12");
  EXPECT_EQ(j["model_version"], "201");
  EXPECT_EQ(j["serial"], "T12-00082937");
  EXPECT_EQ(j["sensor_id"], "METER-TER12-T12-00082937");
}

TEST(FormatInfo, ListsTheProfileAndItsChannelsWithUnitsAndRanges) {
  EXPECT_EQ(FormatInfo("i1", '0', TerosIdentification(), kTeros12),
            R"({"ok":true,"type":"info","id":"i1","address":"0","sdi12_version":"1.3",)"
            R"("vendor":"METER","model":"TER12","model_version":"201","serial":"T12-00082937",)"
            R"("sensor_id":"METER-TER12-T12-00082937","profile":"teros12","channels":[)"
            R"({"name":"vwc","unit":"m3/m3","min":0.000,"max":0.700},)"
            R"({"name":"temperature","unit":"degC","min":-40.0,"max":60.0},)"
            R"({"name":"ec","unit":"uS/cm","min":0,"max":20000}]})"
            "\n");
  const json ph = ParseLine(FormatInfo("", '0', TerosIdentification(), kSoilPh));
  EXPECT_EQ(ph["profile"], "soil-ph");
  ASSERT_EQ(ph["channels"].size(), 2u);
  EXPECT_EQ(ph["channels"][0], json::parse(R"({"name":"ph","unit":"pH","min":2,"max":12})"));
  EXPECT_EQ(ph["channels"][1]["name"], "temperature");
}

TEST(SensorId, OmitsAnEmptySerial) {
  Identification id = TerosIdentification();
  id.serial.clear();
  EXPECT_EQ(SensorId(id), "METER-TER12");
}

ReadingReport GoodReport() {
  ReadingReport report;
  report.seq = 7;
  report.sensor_id = "METER-TER12-T12-00082937";
  report.reading = TerosReading({2650.0, 2}, {22.3, 1}, {120.0, 0});
  report.crc_checked = true;
  report.retries = 1;
  report.duration_ms = 1234;
  return report;
}

TEST(FormatReading, WritesTheDocumentedExample) {
  EXPECT_EQ(FormatReading("r1", GoodReport(), kTeros12),
            R"({"ok":true,"type":"reading","id":"r1","seq":7,)"
            R"("sensor_id":"METER-TER12-T12-00082937","address":"0",)"
            R"("vwc_m3m3":0.332,"temperature_c":22.3,"ec_us_cm":120,)"
            R"("channels":{"vwc":0.332,"temperature":22.3,"ec":120},)"
            R"("status":{"vwc":"ok","temperature":"ok","ec":"ok"},)"
            R"("raw":{"counts":2650.00,"temperature_c":22.3,"ec_us_cm":120},)"
            R"("calibration":"mineral","crc":true,"retries":1,"duration_ms":1234})"
            "\n");
}

TEST(FormatReading, InvalidChannelsAreNullWithTheirStatus) {
  ReadingReport report = GoodReport();
  report.reading = TerosReading({1700.0, 2}, {-9992.0, 0}, {120.0, 0});
  const json j = ParseLine(FormatReading("", report, kTeros12));
  EXPECT_TRUE(j["vwc_m3m3"].is_null());
  EXPECT_TRUE(j["channels"]["vwc"].is_null());
  EXPECT_TRUE(j["channels"]["temperature"].is_null());
  EXPECT_EQ(j["channels"]["ec"], 120);
  EXPECT_EQ(j["status"]["vwc"], "out_of_range");
  EXPECT_TRUE(j["temperature_c"].is_null());
  EXPECT_EQ(j["status"]["temperature"], "sensor_error");
  EXPECT_EQ(j["ec_us_cm"], 120);
  EXPECT_EQ(j["status"]["ec"], "ok");
  EXPECT_DOUBLE_EQ(j["raw"]["counts"].get<double>(), 1700.0);
  EXPECT_DOUBLE_EQ(j["raw"]["temperature_c"].get<double>(), -9992.0);
}

TEST(FormatReading, ASoilPhReadingHasOnlyTheGenericFields) {
  ReadingReport report = GoodReport();
  report.sensor_id = "BIONIC-PH01-PH-00000001";
  const Sdi12Value values[] = {{6.52, 2}, {18.4, 1}};
  report.reading = kSoilPh.Convert(values);
  EXPECT_EQ(FormatReading("r3", report, kSoilPh),
            R"({"ok":true,"type":"reading","id":"r3","seq":7,)"
            R"("sensor_id":"BIONIC-PH01-PH-00000001","address":"0",)"
            R"("channels":{"ph":6.52,"temperature":18.4},)"
            R"("status":{"ph":"ok","temperature":"ok"},)"
            R"("raw":{"ph":6.52,"temperature_c":18.4},"crc":true,"retries":1,"duration_ms":1234})"
            "\n");

  const Sdi12Value alkaline[] = {{13.5, 2}, {18.4, 1}};
  report.reading = kSoilPh.Convert(alkaline);
  const json j = ParseLine(FormatReading("", report, kSoilPh));
  EXPECT_TRUE(j["channels"]["ph"].is_null());
  EXPECT_EQ(j["status"]["ph"], "out_of_range");
  EXPECT_DOUBLE_EQ(j["raw"]["ph"].get<double>(), 13.5);
  EXPECT_DOUBLE_EQ(j["channels"]["temperature"].get<double>(), 18.4);
}

TEST(FormatError, NamesTheCodeAndTheRequest) {
  const json j = ParseLine(
      FormatError("r2", Verb::kRead, Status::Error(ErrorCode::kSensorAbsent, "no reply to 0I!")));
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["type"], "error");
  EXPECT_EQ(j["id"], "r2");
  EXPECT_EQ(j["request"], "READ");
  EXPECT_EQ(j["code"], "sensor_absent");
  EXPECT_EQ(j["message"], "no reply to 0I!");

  const json unknown =
      ParseLine(FormatError("", std::nullopt, Status::Error(ErrorCode::kLineTooLong, "too long")));
  EXPECT_TRUE(unknown["request"].is_null());
  EXPECT_FALSE(unknown.contains("id"));
}

TEST(FormatError, TheLongestErrorStaysWithinTheLineLimit) {
  const std::string message(5000, '\x01');
  const std::string line = FormatError(std::string(kMaxRequestIdBytes, 'x'), Verb::kInfo,
                                       Status::Error(ErrorCode::kSensorGarbled, message));
  EXPECT_LE(line.size(), kMaxResponseLineBytes);
  ParseLine(line);
}

TEST(FormatReading, TheLongestReadingStaysWithinTheLineLimit) {
  ReadingReport report = GoodReport();
  report.seq = 4294967295u;
  report.sensor_id = "METER---" + std::string(13, '"');  // escapes double the serial
  report.retries = 4294967295u;
  report.duration_ms = 4294967295u;
  const std::string id(kMaxRequestIdBytes, 'x');
  // Out of range is the longest status; the most digits SDI-12 allows in each raw value.
  report.reading = TerosReading({-999999.9, 1}, {-9999999, 0}, {0.000001, 6});
  std::string line = FormatReading(id, report, kTeros12);
  EXPECT_LE(line.size(), kMaxResponseLineBytes);
  ParseLine(line);
  // Values in range: the channels and the legacy fields then carry numbers.
  report.reading = TerosReading({3597.8, 1}, {-39.9, 1}, {19999, 0});
  line = FormatReading(id, report, kTeros12);
  EXPECT_LE(line.size(), kMaxResponseLineBytes) << line;
  ParseLine(line);
  const Sdi12Value ph[] = {{-9999999, 0}, {-999999.9, 1}};
  report.reading = kSoilPh.Convert(ph);
  line = FormatReading(id, report, kSoilPh);
  EXPECT_LE(line.size(), kMaxResponseLineBytes);
  ParseLine(line);
}

}  // namespace
}  // namespace bionic::firmware
