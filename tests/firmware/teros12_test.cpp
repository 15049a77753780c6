#include "sensor_core/teros12.h"

#include <gtest/gtest.h>

namespace bionic::firmware {
namespace {

Sdi12Value V(double value, uint8_t decimals = 1) { return Sdi12Value{value, decimals}; }

TEST(MineralVwc, MatchesTheManualsCheckValues) {
  // TEROS-12 manual: the verification clip values 2650 and 2730 read as 0.332 and 0.363.
  EXPECT_NEAR(MineralVwcM3M3(2650.0), 0.332, 0.0005);
  EXPECT_NEAR(MineralVwcM3M3(2730.0), 0.363, 0.0005);
  EXPECT_NEAR(MineralVwcM3M3(2650.0), 0.332335, 1e-9);
}

TEST(MineralVwc, CrossesTheRangeLimitsWhereTheCalibrationSays) {
  EXPECT_NEAR(MineralVwcM3M3(1793.25), 0.0, 1e-4);
  EXPECT_NEAR(MineralVwcM3M3(3597.83), 0.70, 1e-4);
}

TEST(ConvertTeros12, ConvertsAGoodReading) {
  const Teros12Reading r = ConvertTeros12(V(2650.0, 2), V(22.3), V(120, 0), Teros12Options{});
  EXPECT_EQ(r.vwc_m3m3.status, ChannelStatus::kOk);
  EXPECT_NEAR(r.vwc_m3m3.value, 0.332, 0.0005);
  EXPECT_EQ(r.temperature_c.status, ChannelStatus::kOk);
  EXPECT_DOUBLE_EQ(r.temperature_c.value, 22.3);
  EXPECT_EQ(r.ec_us_cm.status, ChannelStatus::kOk);
  EXPECT_DOUBLE_EQ(r.ec_us_cm.value, 120.0);
  EXPECT_DOUBLE_EQ(r.raw_counts.value, 2650.0);
  EXPECT_EQ(r.raw_counts.decimals, 2);
}

TEST(ConvertTeros12, FlagsValuesOutsideTheManualsRanges) {
  const Teros12Options options;
  // Dry sand in air reads below the calibration's 0 m³/m³.
  EXPECT_EQ(ConvertTeros12(V(1700), V(20), V(0), options).vwc_m3m3.status,
            ChannelStatus::kOutOfRange);
  EXPECT_EQ(ConvertTeros12(V(3700), V(20), V(0), options).vwc_m3m3.status,
            ChannelStatus::kOutOfRange);
  EXPECT_EQ(ConvertTeros12(V(2000), V(-40.1), V(0), options).temperature_c.status,
            ChannelStatus::kOutOfRange);
  EXPECT_EQ(ConvertTeros12(V(2000), V(60.1), V(0), options).temperature_c.status,
            ChannelStatus::kOutOfRange);
  EXPECT_EQ(ConvertTeros12(V(2000), V(20), V(20001), options).ec_us_cm.status,
            ChannelStatus::kOutOfRange);
  EXPECT_EQ(ConvertTeros12(V(2000), V(20), V(-1), options).ec_us_cm.status,
            ChannelStatus::kOutOfRange);
}

TEST(ConvertTeros12, RangeLimitsAreInclusive) {
  const Teros12Reading r = ConvertTeros12(V(2000), V(-40.0), V(20000, 0), Teros12Options{});
  EXPECT_EQ(r.temperature_c.status, ChannelStatus::kOk);
  EXPECT_EQ(r.ec_us_cm.status, ChannelStatus::kOk);
  EXPECT_EQ(ConvertTeros12(V(2000), V(60.0), V(0), Teros12Options{}).temperature_c.status,
            ChannelStatus::kOk);
}

TEST(ConvertTeros12, Minus9999InvalidatesEveryChannel) {
  for (int field = 0; field < 3; ++field) {
    const Teros12Reading r =
        ConvertTeros12(V(field == 0 ? -9999 : 2650), V(field == 1 ? -9999 : 20),
                       V(field == 2 ? -9999 : 100), Teros12Options{});
    EXPECT_EQ(r.vwc_m3m3.status, ChannelStatus::kSensorError) << field;
    EXPECT_EQ(r.temperature_c.status, ChannelStatus::kSensorError) << field;
    EXPECT_EQ(r.ec_us_cm.status, ChannelStatus::kSensorError) << field;
  }
}

TEST(ConvertTeros12, OtherErrorValuesInvalidateOnlyTheirChannel) {
  Teros12Reading r = ConvertTeros12(V(2650), V(-9992), V(100), Teros12Options{});
  EXPECT_EQ(r.vwc_m3m3.status, ChannelStatus::kOk);
  EXPECT_EQ(r.temperature_c.status, ChannelStatus::kSensorError);
  EXPECT_EQ(r.ec_us_cm.status, ChannelStatus::kOk);

  r = ConvertTeros12(V(-9991), V(20), V(100), Teros12Options{});
  EXPECT_EQ(r.vwc_m3m3.status, ChannelStatus::kSensorError);
  EXPECT_EQ(r.temperature_c.status, ChannelStatus::kOk);
}

TEST(IsTeros12ErrorValue, KnowsExactlyTheThreeValues) {
  EXPECT_TRUE(IsTeros12ErrorValue(-9999.0));
  EXPECT_TRUE(IsTeros12ErrorValue(-9992.0));
  EXPECT_TRUE(IsTeros12ErrorValue(-9991.0));
  EXPECT_FALSE(IsTeros12ErrorValue(-9990.0));
  EXPECT_FALSE(IsTeros12ErrorValue(-9998.0));
  EXPECT_FALSE(IsTeros12ErrorValue(9999.0));
}

TEST(Teros12Options, ValidateNamesTheBrokenRange) {
  EXPECT_TRUE(Teros12Options{}.Validate().ok());
  Teros12Options options;
  options.temperature_min_c = 70.0;
  const Status status = options.Validate();
  EXPECT_EQ(status.code(), ErrorCode::kInvalidOptions);
  EXPECT_NE(status.message().find("temperature_min_c"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace bionic::firmware
