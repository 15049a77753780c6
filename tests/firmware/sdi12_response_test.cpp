#include "sensor_core/sdi12_response.h"

#include <gtest/gtest.h>

#include <string>

#include "sensor_core/sdi12_crc.h"

namespace bionic::firmware {
namespace {

std::string WithCrc(const std::string& reply) {
  const auto crc = EncodeSdi12Crc(Sdi12Crc16(reply));
  return reply + std::string(crc.data(), crc.size());
}

TEST(ParseMeasureAck, ReadsReadyTimeAndValueCount) {
  Result<MeasureAck> ack = ParseMeasureAck("00013", '0');
  ASSERT_TRUE(ack.ok()) << ack.status().ToString();
  EXPECT_EQ(ack.value().ready_in_s, 1);
  EXPECT_EQ(ack.value().value_count, 3);

  ack = ParseMeasureAck("A9995", 'A');
  ASSERT_TRUE(ack.ok());
  EXPECT_EQ(ack.value().ready_in_s, 999);
  EXPECT_EQ(ack.value().value_count, 5);
}

TEST(ParseMeasureAck, RejectsTruncatedGarbledAndForeignReplies) {
  for (const char* reply : {"0001", "000130", "0a013", "0 013", "", "10013", "0001\x7f"}) {
    Result<MeasureAck> ack = ParseMeasureAck(reply, '0');
    ASSERT_FALSE(ack.ok()) << reply;
    EXPECT_EQ(ack.status().code(), ErrorCode::kSensorGarbled) << reply;
  }
}

TEST(ParseDataBlock, ReadsSignedValuesWithTheirDecimals) {
  Result<DataBlock> block = ParseDataBlock("0+2650.00-5.3+120", '0', false);
  ASSERT_TRUE(block.ok()) << block.status().ToString();
  ASSERT_EQ(block.value().count, 3u);
  EXPECT_DOUBLE_EQ(block.value().values[0].value, 2650.0);
  EXPECT_EQ(block.value().values[0].decimals, 2);
  EXPECT_DOUBLE_EQ(block.value().values[1].value, -5.3);
  EXPECT_EQ(block.value().values[1].decimals, 1);
  EXPECT_DOUBLE_EQ(block.value().values[2].value, 120.0);
  EXPECT_EQ(block.value().values[2].decimals, 0);
}

TEST(ParseDataBlock, ReadsATeros12ReplyAsPrintedByThirdParties) {
  // A TEROS-12 with firmware 2.01 on address 1, as logged by an ESP-IDF driver.
  Result<DataBlock> block = ParseDataBlock("1+1807.82+21.0+1", '1', false);
  ASSERT_TRUE(block.ok());
  ASSERT_EQ(block.value().count, 3u);
  EXPECT_DOUBLE_EQ(block.value().values[0].value, 1807.82);
  EXPECT_DOUBLE_EQ(block.value().values[1].value, 21.0);
  EXPECT_DOUBLE_EQ(block.value().values[2].value, 1.0);
}

TEST(ParseDataBlock, ReadsErrorValuesAsNumbers) {
  Result<DataBlock> block = ParseDataBlock("0-9999-9992-9991", '0', false);
  ASSERT_TRUE(block.ok());
  ASSERT_EQ(block.value().count, 3u);
  EXPECT_DOUBLE_EQ(block.value().values[0].value, -9999.0);
  EXPECT_DOUBLE_EQ(block.value().values[1].value, -9992.0);
  EXPECT_DOUBLE_EQ(block.value().values[2].value, -9991.0);
}

TEST(ParseDataBlock, AcceptsTheSdi12ValueLimits) {
  Result<DataBlock> block = ParseDataBlock("0+9999999-.5+0.000001", '0', false);
  ASSERT_TRUE(block.ok()) << block.status().ToString();
  EXPECT_DOUBLE_EQ(block.value().values[0].value, 9999999.0);
  EXPECT_DOUBLE_EQ(block.value().values[1].value, -0.5);
  EXPECT_DOUBLE_EQ(block.value().values[2].value, 0.000001);
  EXPECT_EQ(block.value().values[2].decimals, 6);
}

TEST(ParseDataBlock, AnEmptyBlockMeansNoData) {
  Result<DataBlock> block = ParseDataBlock("0", '0', false);
  ASSERT_TRUE(block.ok());
  EXPECT_EQ(block.value().count, 0u);
}

TEST(ParseDataBlock, RejectsGarbledValues) {
  for (const char* reply : {
           "0+26x0.00+22.3+120",      // a letter in a value
           "02650.00+22.3+120",       // first value without sign
           "0+2650.00+22.3+",         // truncated: sign without digits
           "0+2650.+22.3+120",        // point without decimals
           "0+26.50.0+1+1",           // two points
           "0+12345678+1+1",          // eight digits
           "0+1+2+3+4+5+6+7+8+9+10",  // ten values
           "0+2650.00 +22.3",         // space
           "1+2650.00+22.3+120",      // another address
           "",                        // nothing
       }) {
    Result<DataBlock> block = ParseDataBlock(reply, '0', false);
    ASSERT_FALSE(block.ok()) << reply;
    EXPECT_EQ(block.status().code(), ErrorCode::kSensorGarbled) << reply;
  }
}

TEST(ParseDataBlock, RejectsMoreThan75ValueCharacters) {
  std::string reply = "0";
  while (reply.size() < 77) reply += "+1";
  ASSERT_EQ(reply.size(), 77u);
  EXPECT_EQ(ParseDataBlock(reply, '0', false).status().code(), ErrorCode::kSensorGarbled);
}

TEST(ParseDataBlock, VerifiesTheCrc) {
  const std::string good = WithCrc("0+2650.00+22.3+120");
  Result<DataBlock> block = ParseDataBlock(good, '0', true);
  ASSERT_TRUE(block.ok()) << block.status().ToString();
  EXPECT_EQ(block.value().count, 3u);
  EXPECT_DOUBLE_EQ(block.value().values[0].value, 2650.0);

  EXPECT_TRUE(ParseDataBlock("0+3.14OqZ", '0', true).ok());  // the SDI-12 spec's example
}

TEST(ParseDataBlock, ACrcCharacterMayBeDel) {
  // 0x40 | 0x3F = 0x7F: valid in a CRC, where nothing else may be non-printable.
  const std::string reply = WithCrc("0+1700.00-9991.0+250");
  ASSERT_EQ(reply.back(), '\x7f');
  Result<DataBlock> block = ParseDataBlock(reply, '0', true);
  ASSERT_TRUE(block.ok()) << block.status().ToString();
  EXPECT_EQ(block.value().count, 3u);
  EXPECT_EQ(ParseDataBlock("0+1700\x7f", '0', false).status().code(), ErrorCode::kSensorGarbled);
}

TEST(ParseDataBlock, ReportsCrcFailures) {
  std::string flipped = WithCrc("0+2650.00+22.3+120");
  flipped[3] = '7';  // one digit changed in transit: 2750.00
  for (const std::string& reply : {flipped, std::string("0+2650.00+22.3+120"), std::string("0OqZ"),
                                   std::string("0+3.14OqY"), std::string("0Oq")}) {
    Result<DataBlock> block = ParseDataBlock(reply, '0', true);
    ASSERT_FALSE(block.ok()) << reply;
    EXPECT_EQ(block.status().code(), ErrorCode::kSensorCrc) << reply;
  }
}

TEST(ParseDataBlock, AGarbledReplyWithAMatchingCrcIsGarbled) {
  Result<DataBlock> block = ParseDataBlock(WithCrc("0+26?0.00+22.3+120"), '0', true);
  ASSERT_FALSE(block.ok());
  EXPECT_EQ(block.status().code(), ErrorCode::kSensorGarbled);
}

TEST(ParseIdentification, SplitsTheFixedWidthFields) {
  Result<Identification> id = ParseIdentification("013METER   TER12 201T12-00082937", '0');
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  EXPECT_EQ(id.value().sdi12_version, "1.3");
  EXPECT_EQ(id.value().vendor, "METER");
  EXPECT_EQ(id.value().model, "TER12");
  EXPECT_EQ(id.value().model_version, "201");
  EXPECT_EQ(id.value().serial, "T12-00082937");
}

TEST(ParseIdentification, TheSerialIsOptional) {
  Result<Identification> id = ParseIdentification("313METER   TER12 112", '3');
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(id.value().model_version, "112");
  EXPECT_EQ(id.value().serial, "");
}

TEST(ParseIdentification, RejectsMalformedIdentifications) {
  for (const char* reply : {
           "013METER   TER12 20",                   // 19 characters
           "013METER   TER12 201T12-000829370000",  // 36 characters
           "0x3METER   TER12 201T12-00082937",      // version not digits
           "113METER   TER12 201T12-00082937",      // another address
           "013METER\t  TER12 201T12-00082937",     // tab
       }) {
    Result<Identification> id = ParseIdentification(reply, '0');
    ASSERT_FALSE(id.ok()) << reply;
    EXPECT_EQ(id.status().code(), ErrorCode::kSensorGarbled) << reply;
  }
}

TEST(IsServiceRequest, IsJustTheAddress) {
  EXPECT_TRUE(IsServiceRequest("0", '0'));
  EXPECT_FALSE(IsServiceRequest("1", '0'));
  EXPECT_FALSE(IsServiceRequest("00", '0'));
  EXPECT_FALSE(IsServiceRequest("", '0'));
}

}  // namespace
}  // namespace bionic::firmware
